// FASTSIM, its table and Polach's method (railhopf/creep/*.hpp) against Kalker's linear theory,
// Carter's closed form and their own limits.
#include <cmath>
#include <stdexcept>
#include <string>

#include "harness.hpp"
#include "railhopf/creep/laws.hpp"

using namespace railhopf::creep;

namespace {
// The centred tread patch of S1002 on 60E1 as `railhopf contact` gives it (README: a = 4.431 mm,
// b = 9.423 mm, f11 = 12.800 MN, f22 = 10.308 MN, f23 = 20.349 kN m, f33 = 294.90 N m^2 at
// G = 82.677 GPa: C11 3.708, C22 2.986, C23 0.912, C33 2.046), 55 kN, mu 0.3.
const Patch kTread{4.431e-3, 9.423e-3, 55e3, 0.3, 8.2677e10, 3.708, 2.986, 0.912, 2.046};

bool throws_naming(void (*f)(), const char* text) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return std::string(e.what()).find(text) != std::string::npos;
  }
  return false;
}
}  // namespace

// Kalker's linear theory at small creepage (xi = 1e-7: the adhesion area is the whole patch):
// every law gives Fx = -G ab C11 xi_x, Fy = -G ab C22 xi_y and -G (ab)^1.5 C23 xi_sp.
TEST(every_law_approaches_kalkers_linear_theory) {
  const Coefficients f = kTread.linear();
  const double xi = 1e-7, phi = 1e-5;
  for (Law law : {Law::she, Law::fastsim, Law::polach}) {
    for (bool grid : {true, false}) {
      if (grid && law != Law::fastsim) continue;
      const LawOptions o{grid, {}, {}, 0.0};
      const Forces fx = forces(law, kTread, xi, 0.0, 0.0, o), fy = forces(law, kTread, 0.0, xi, 0.0, o);
      const Forces fs = forces(law, kTread, 0.0, 0.0, phi, o);
      NOTE("%s%s: Fx %.5f, Fy %.5f, Fy(spin) %.5f of linear", law_name(law), grid ? " (grid)" : "",
           fx.Fx / (-f.f33 * xi), fy.Fy / (-f.f11 * xi), fs.Fy / (-f.f12 * phi));
      CHECK_CLOSE(fx.Fx / (-f.f33 * xi), 1.0, 0.02);
      CHECK_CLOSE(fy.Fy / (-f.f11 * xi), 1.0, 0.02);
      CHECK_CLOSE(fs.Fy / (-f.f12 * phi), 1.0, 0.02);
    }
  }
}

// The grid FASTSIM converges to the linear theory at second order in the element size.
TEST(fastsim_grid_converges_to_the_linear_theory) {
  const double xi = 1e-7, exact = -kTread.linear().f33 * xi;
  double previous = 0.0;
  for (int n : {10, 20, 40}) {
    const double error = std::fabs(fastsim(kTread, xi, 0.0, 0.0, {n, n}).Fx / exact - 1.0);
    NOTE("grid %d x %d: relative error %.2e", n, n, error);
    if (previous > 0.0) CHECK_CLOSE(previous / error, 4.0, 0.3);
    previous = error;
  }
}

// Full slip: at a creepage far beyond saturation the force is mu N.
TEST(fastsim_and_polach_slide_at_mu_N) {
  const double muN = kTread.mu * kTread.N;
  for (Law law : {Law::fastsim, Law::polach}) {
    const LawOptions grid{true, {40, 40}, {}, 0.0};
    const Forces f = forces(law, kTread, 0.3, 0.4, 0.0, grid);
    CHECK_CLOSE(std::hypot(f.Fx, f.Fy) / muN, 1.0, 0.01);
    // Polach along the creepage; FASTSIM (one flexibility per creepage) along (C11 xi_x, C22 xi_y)
    const double direction = law == Law::polach ? 0.75 : 0.75 * kTread.c11 / kTread.c22;
    CHECK_CLOSE(f.Fx / f.Fy, direction, 0.01);
    const Forces t = forces(law, kTread, 0.3, 0.4, 0.0);
    CHECK_CLOSE(std::hypot(t.Fx, t.Fy) / muN, 1.0, 0.01);
  }
}

// Carter's closed form (two-dimensional rolling, Carter 1926): F / (mu N) = 1 - (1 - v)^2 for
// v < 1, 1 beyond, per strip of half-length a(y) = a sqrt(1 - y^2/b^2) under the Hertz pressure
// (normal load per strip ~ 1 - Y^2, v ~ 1 / sqrt(1 - Y^2): the strip limit of an elongated patch, b >> a), both with Kalker's
// linear slope. FASTSIM's parabolic pressure bounds the traction with another shape (per strip
// 1 - (1 - u)^3): Kalker's simplified theory is 4.9 % of mu N off Carter at worst (measured with 60
// points of quadrature, v0 ~ 0.5), asserted at 5.5 %.
TEST(fastsim_on_the_strip_limit_against_carter) {
  const double rho = 0.02;  // a / b
  const auto quad = [](auto f) {  // Gauss-Chebyshev-like midpoint rule in Y = sin(t) over [-1, 1]
    double s = 0.0;
    const int n = 2000;
    for (int k = 0; k < n; ++k) {
      const double t = -0.5 * M_PI + (k + 0.5) * M_PI / n, Y = std::sin(t);
      s += f(Y) * std::cos(t) * M_PI / n;
    }
    return s;
  };
  const double NC = quad([](double Y) { return 1.0 - Y * Y; });
  const double slope = quad([](double Y) { return 2.0 * std::sqrt(1.0 - Y * Y); }) / NC;  // dF/dv0 / (mu N)
  double worst = 0.0;
  for (double F_linear = 0.05; F_linear <= 3.0; F_linear += 0.05) {  // linear force / (mu N)
    const double v0 = F_linear / slope;
    const double carter = quad([&](double Y) {
                            const double v = v0 / std::sqrt(std::max(1e-300, 1.0 - Y * Y));
                            return (1.0 - Y * Y) * (v < 1.0 ? 1.0 - (1.0 - v) * (1.0 - v) : 1.0);
                          }) / NC;
    const double fast = -fastsim_normalised(F_linear, 0.0, 0.0, rho, {60, 60}).Fx;
    worst = std::max(worst, std::fabs(fast - carter));
  }
  NOTE("FASTSIM against Carter on the strip limit: %.4f of mu N at worst", worst);
  CHECK(worst < 0.055);
  // the same initial slope: at small creepage both are linear
  CHECK_CLOSE(-fastsim_normalised(1e-4, 0.0, 0.0, rho, {60, 60}).Fx / 1e-4, 1.0, 1e-3);
}

// The table against the grid it was built on (20 x 20), over |ux|, |uy| <= 6 (beyond 6 times the
// saturation force's linear creepage), |us| <= 1, rho in [0.3, 3.3]: within 1 % of mu N at every one
// of 2000 random points, 0.74 % at worst (measured; 1.11 % with the coarser table of 17 magnitudes and
// 9 directions).
TEST(fastsim_table_against_its_grid) {
  const FastsimTable& table = FastsimTable::instance();
  unsigned state = 12345u;
  const auto uniform = [&](double lo, double hi) {
    state = state * 1664525u + 1013904223u;
    return lo + (hi - lo) * (state >> 8) / 16777216.0;
  };
  int within = 0, n = 2000;
  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    const double ux = uniform(-6, 6), uy = uniform(-6, 6), us = uniform(-1, 1), rho = std::exp(uniform(-1.2, 1.2));
    const Forces g = fastsim_normalised(ux, uy, us, rho), t = table.normalised(ux, uy, us, rho);
    const double e = std::max(std::fabs(g.Fx - t.Fx), std::fabs(g.Fy - t.Fy));
    within += e <= 0.01 ? 1 : 0;
    worst = std::max(worst, e);
  }
  NOTE("table within 1 %% of mu N at %d of %d points, worst %.4f", within, n, worst);
  CHECK(within == n);
  CHECK(worst < 0.01);
  // exact at its nodes (r = 1, theta = pi/4, phi = 0, rho = 1)
  const Forces g = fastsim_normalised(std::sqrt(0.5), std::sqrt(0.5), 0.0, 1.0),
               t = table.normalised(std::sqrt(0.5), std::sqrt(0.5), 0.0, 1.0);
  CHECK_CLOSE(t.Fx, g.Fx, 1e-12);
  CHECK_CLOSE(t.Fy, g.Fy, 1e-12);
  // symmetries: F(-u) = -F(u); mirrored lateral creepage and spin mirror Fy
  const Forces a = table.normalised(0.7, -1.3, 0.4, 0.6), b = table.normalised(-0.7, 1.3, -0.4, 0.6);
  CHECK_CLOSE(a.Fx, -b.Fx, 1e-14);
  CHECK_CLOSE(a.Fy, -b.Fy, 1e-14);
}

// Polach (1999): F = (2 mu N / pi) (eps / (1 + eps^2) + atan eps) along the creepage; the spin
// term vanishes without spin. Falling friction (Polach 2005): at large slip speed mu -> A mu0.
TEST(polach_closed_form_and_falling_friction) {
  const double muN = kTread.mu * kTread.N;
  const double xi = 2e-3;
  const double eps = kTread.G * M_PI * kTread.a * kTread.b * kTread.c11 * xi / (4.0 * muN);
  const double expected = 2.0 * muN / M_PI * (eps / (1.0 + eps * eps) + std::atan(eps));
  CHECK_CLOSE(-polach(kTread, xi, 0.0, 0.0).Fx, expected, 1e-9 * expected);
  const PolachFriction dry{1.0, 0.4, 0.4, 0.6};  // Polach 2005, dry rail
  const Forces slow = polach(kTread, 0.5, 0.0, 0.0, 0.0, dry), fast = polach(kTread, 0.5, 0.0, 0.0, 200.0, dry);
  // eps is large at xi = 0.5: F -> (2 mu N / pi)(kS eps atan -> pi/2) = mu N, with mu at w = V xi
  CHECK_CLOSE(-fast.Fx / muN, 0.4, 0.01);
  CHECK_CLOSE(-slow.Fx / muN, 1.0, 0.01);
}

// Bad input: one line naming the value.
TEST(bad_creep_input_is_named) {
  CHECK(throws_naming([] { check_input(kTread, std::nan(""), 0.0, 0.0); }, "xi_x = nan"));
  CHECK(throws_naming([] { Patch p = kTread; p.N = -1.0; check_input(p, 0.0, 0.0, 0.0); }, "normal load N = -1 N"));
  CHECK(throws_naming([] { Patch p = kTread; p.b = 0.0; check_input(p, 0.0, 0.0, 0.0); }, "semi-axis b = 0 m"));
  CHECK(throws_naming([] { law_named("kalker"); }, "unknown creep law 'kalker'"));
  CHECK(throws_naming([] { law_of(7.0); }, "creep = 7"));
  // an unloaded patch (lifted wheel) carries no force under any law
  Patch lifted = kTread;
  lifted.N = 0.0;
  for (Law law : {Law::she, Law::fastsim, Law::polach}) CHECK(forces(law, lifted, 1e-3, 1e-3, 0.1).Fx == 0.0);
}
