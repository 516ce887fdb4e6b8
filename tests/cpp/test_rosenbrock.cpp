// The Rosenbrock-W method ROS34PW2 (railhopf/rosenbrock.hpp) against closed-form solutions: its
// order on a stiff linear system (eigenvalues -1e4, -100, -1 +- 5i, exp(At) in closed form), with
// the differenced Jacobian and with a wrong one (the W property), on Prothero & Robinson's
// non-autonomous stiff problem, adaptive steps on a non-stiff oscillator beside Dormand-Prince,
// its dense output and events, and the step counts on the stiff system.
#include <cmath>
#include <vector>

#include "harness.hpp"
#include "models.hpp"
#include "railhopf/integrate.hpp"

using namespace railhopf;
using rh_test::fitted_order;
using rh_test::Oscillator;

namespace {

const double kPi = std::acos(-1.0);

// x' = A x, A = Q B Q^T with Q a rotation by 0.7 rad in each of the planes (0, 2), (1, 3) and B
// block-diagonal: [[-1, 5], [-5, -1]] on states 0, 1, -1e4 on 2 and -100 on 3. In the rotated
// coordinates z = Q^T x: z0 + i z1 = e^{(-1 - 5i) t} (z0 + i z1)(0), z2 = e^{-1e4 t} z2(0),
// z3 = e^{-100 t} z3(0).
struct StiffLinear : Model {
  double c = std::cos(0.7), s = std::sin(0.7);
  double slow = 1.0;  // the oscillatory block is slow * B's (a wrong Jacobian for the W test)
  int n_states() const override { return 4; }
  void to_z(const double* x, double* z) const {  // z = Q^T x
    z[0] = c * x[0] + s * x[2];
    z[2] = -s * x[0] + c * x[2];
    z[1] = c * x[1] + s * x[3];
    z[3] = -s * x[1] + c * x[3];
  }
  void from_z(const double* z, double* x) const {  // x = Q z
    x[0] = c * z[0] - s * z[2];
    x[2] = s * z[0] + c * z[2];
    x[1] = c * z[1] - s * z[3];
    x[3] = s * z[1] + c * z[3];
  }
  void rhs(double, const double* x, double, double* dx) const override {
    double z[4], dz[4];
    to_z(x, z);
    dz[0] = slow * (-z[0] + 5.0 * z[1]);
    dz[1] = slow * (-5.0 * z[0] - z[1]);
    dz[2] = -1e4 * z[2];
    dz[3] = -100.0 * z[3];
    from_z(dz, dx);
  }
  std::vector<double> exact(const std::vector<double>& x0, double t) const {
    double z[4], x[4];
    to_z(x0.data(), z);
    const double e = std::exp(-t), a = z[0], b = z[1];
    z[0] = e * (a * std::cos(5 * t) + b * std::sin(5 * t));
    z[1] = e * (-a * std::sin(5 * t) + b * std::cos(5 * t));
    z[2] *= std::exp(-1e4 * t);
    z[3] *= std::exp(-100.0 * t);
    from_z(z, x);
    return {x[0], x[1], x[2], x[3]};
  }
};

// Prothero & Robinson (1974): y' = lambda (y - sin t) + cos t, y(0) = 0: y = sin t for any lambda.
struct ProtheroRobinson : Model {
  double lambda = -1e5;
  int n_states() const override { return 1; }
  void rhs(double t, const double* x, double, double* dx) const override {
    dx[0] = lambda * (x[0] - std::sin(t)) + std::cos(t);
  }
};

// x0' = x1, x1' = -25 x0 - 0.4 x1 + 30 x2, x2' = -5000 x2: a stiff state that decays on its own.
struct Decoupled : Model {
  int n_states() const override { return 3; }
  void rhs(double, const double* x, double, double* dx) const override {
    dx[0] = x[1];
    dx[1] = -25.0 * x[0] - 0.4 * x[1] + 30.0 * x[2];
    dx[2] = -5000.0 * x[2];
  }
};

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, std::fabs(a[i] - b[i]));
  return e;
}

// Fixed steps of ros34pw2 (n on [0, t1]).
Solver fixed_ros(double h) {
  Solver o;
  o.method = Method::ros34pw2;
  o.step = h;
  return o;
}

const std::vector<double> kX0 = {1.0, 0.5, -0.3, 0.8};

}  // namespace

// Order 3 on the stiff linear system with steps from h |lambda_max| = 1000 down to 60: the stiff
// components are damped (L-stable), the oscillatory one converges at order 3.
TEST(ros34pw2_order_three_on_stiff_linear_system) {
  const StiffLinear m;
  const double t1 = 2.0;
  std::vector<double> h, e;
  for (int n : {20, 40, 80, 160, 320}) {
    const Solution s = integrate(m, 0.0, 0.0, kX0, t1, fixed_ros(t1 / n), SaveAt{}, {});
    CHECK(s.status == Status::success);
    CHECK(s.naccept == n);
    h.push_back(t1 / n);
    e.push_back(max_abs_diff(s.x_last, m.exact(kX0, t1)));
  }
  const double p = fitted_order(h, e);
  NOTE("ROS34PW2 order on the stiff linear system: %.3f (errors %.2e .. %.2e)", p, e.front(), e.back());
  CHECK_CLOSE(p, 3.0, 0.2);
}

// The W property: with a wrong Jacobian in the W-matrix (the oscillatory block's halved, the
// stiff ones exact, so that the stiff components stay damped) the method keeps order 3.
TEST(ros34pw2_keeps_order_three_with_a_wrong_jacobian) {
  StiffLinear m, wrong;
  wrong.slow = 0.5;
  const double t1 = 2.0;
  std::vector<double> h, e;
  for (int n : {40, 80, 160, 320, 640}) {
    const double dt = t1 / n;
    WStepper w(ros34pw2(), 4);
    std::vector<double> x(kX0), f0(4), xn(4), err(4), fw(4);
    auto f = [&](double t, const std::vector<double>& xx, std::vector<double>& out) { m.rhs(t, xx.data(), 0.0, out.data()); };
    auto f_wrong = [&](double t, const std::vector<double>& xx, std::vector<double>& out) {
      wrong.rhs(t, xx.data(), 0.0, out.data());
    };
    wrong.rhs(0.0, x.data(), 0.0, fw.data());
    w.form_jacobian(f_wrong, 0.0, x, fw);  // held for every step
    for (int k = 0; k < n; ++k) {
      f(k * dt, x, f0);
      w.step(f, k * dt, x, f0, dt, xn, err);
      x = xn;
    }
    CHECK(w.jacobians() == 1);
    h.push_back(dt);
    e.push_back(max_abs_diff(x, m.exact(kX0, t1)));
  }
  const double p = fitted_order(h, e);
  NOTE("ROS34PW2 order with a wrong Jacobian: %.3f (errors %.2e .. %.2e)", p, e.front(), e.back());
  CHECK_CLOSE(p, 3.0, 0.25);
}

// Prothero-Robinson at lambda = -1e5 (h |lambda| from 5e3 to 3e2): the error stays at the level
// of the stiffly accurate method's stage order, far below the explicit stability limit's steps,
// and falls with h.
TEST(ros34pw2_prothero_robinson) {
  const ProtheroRobinson m;
  const double t1 = 1.0;
  std::vector<double> h, e;
  for (int n : {20, 40, 80, 160, 320}) {
    const Solution s = integrate(m, 0.0, 0.0, {0.0}, t1, fixed_ros(t1 / n), SaveAt{}, {});
    CHECK(s.status == Status::success);
    h.push_back(t1 / n);
    e.push_back(std::fabs(s.x_last[0] - std::sin(t1)));
  }
  const double p = fitted_order(h, e);
  NOTE("ROS34PW2 on Prothero-Robinson, lambda -1e5: order %.3f (errors %.2e .. %.2e)", p, e.front(), e.back());
  CHECK(e.back() < 1e-7);
  CHECK(p > 1.8);
}

// Adaptive steps on a non-stiff oscillator: the error follows the tolerance like Dormand-Prince's
// (within 50 rtol over ten periods), at more steps (order 3 against 5).
TEST(ros34pw2_adaptive_against_dopri5_on_a_non_stiff_oscillator) {
  const Oscillator osc;
  const double t1 = 20.0 * kPi;
  for (double rtol : {1e-5, 1e-7}) {
    Solver o;
    o.method = Method::ros34pw2;
    o.rtol = rtol;
    o.atol = rtol * 1e-2;
    Solver d = o;
    d.method = Method::dopri5;
    const Solution s = integrate(osc, 0.0, 0.0, {1.0, 0.0}, t1, o, SaveAt{}, {});
    const Solution r = integrate(osc, 0.0, 0.0, {1.0, 0.0}, t1, d, SaveAt{}, {});
    CHECK(s.status == Status::success);
    const double err = std::max(std::fabs(s.x_last[0] - 1.0), std::fabs(s.x_last[1]));
    const double err_dp = std::max(std::fabs(r.x_last[0] - 1.0), std::fabs(r.x_last[1]));
    NOTE("rtol %.0e: ros34pw2 error %.2e in %ld steps (%ld Jacobians), dopri5 %.2e in %ld", rtol, err, s.naccept,
         s.njev, err_dp, r.naccept);
    CHECK(err < 50.0 * rtol);
    CHECK(max_abs_diff(s.x_last, r.x_last) < 50.0 * rtol);
  }
}

// Dense output (cubic Hermite) and events on the stiff system's oscillatory component: the
// crossings of x0 = 0 against the closed form located by bisection on it.
TEST(ros34pw2_dense_output_and_events) {
  const StiffLinear m;
  Solver o;
  o.method = Method::ros34pw2;
  o.rtol = 1e-9;
  o.atol = 1e-12;
  const double t1 = 2.0;
  std::vector<double> ts;
  for (int k = 1; k < 40; ++k) ts.push_back(0.05 * k);
  const Solution s = integrate(m, 0.0, 0.0, kX0, t1, o, SaveAt{ts, 0}, {{0, 0.0, 0}});
  CHECK(s.status == Status::success);
  double e = 0.0;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const std::vector<double> xk(s.x.begin() + 4 * k, s.x.begin() + 4 * k + 4);
    e = std::max(e, max_abs_diff(xk, m.exact(kX0, ts[k])));
  }
  CHECK(e < 1e-6);
  CHECK(!s.t_event.empty());
  double e_ev = 0.0;
  for (double te : s.t_event) {
    double a = te - 0.02, b = te + 0.02;  // closed-form root of x0(t) near te
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (a + b);
      ((m.exact(kX0, a)[0] < 0) == (m.exact(kX0, mid)[0] < 0) ? a : b) = mid;
    }
    e_ev = std::max(e_ev, std::fabs(te - 0.5 * (a + b)));
  }
  NOTE("ros34pw2 dense output error %.2e at 39 times, %zu events within %.2e s", e, s.t_event.size(), e_ev);
  CHECK(e_ev < 1e-6);
}

// On the stiff system (lambda -1e4) the W-method's steps follow the accuracy of the slow
// components; Dormand-Prince's are held near its stability limit 3.3 / 1e4 s (6.7 times as many
// steps at rtol 1e-6, where the order-3 method's steps are themselves accuracy-limited).
TEST(ros34pw2_steps_on_the_stiff_system) {
  const StiffLinear m;
  Solver o;
  o.method = Method::ros34pw2;
  o.rtol = 1e-6;
  o.atol = 1e-9;
  Solver d = o;
  d.method = Method::dopri5;
  const Solution s = integrate(m, 0.0, 0.0, kX0, 2.0, o, SaveAt{}, {});
  const Solution r = integrate(m, 0.0, 0.0, kX0, 2.0, d, SaveAt{}, {});
  CHECK(s.status == Status::success && r.status == Status::success);
  NOTE("stiff system, rtol 1e-6: ros34pw2 %ld steps (%ld rhs, %ld Jacobians, error %.1e), dopri5 %ld (%ld rhs)",
       s.naccept, s.nfev, s.njev, max_abs_diff(s.x_last, m.exact(kX0, 2.0)), r.naccept, r.nfev);
  CHECK(max_abs_diff(s.x_last, m.exact(kX0, 2.0)) < 1e-4);
  CHECK(r.naccept > 2.0 / (3.4 / 1e4));  // at least t1 / h_stable
  CHECK(s.naccept * 5 < r.naccept);
}

// Method::automatic: on the non-stiff oscillator it never leaves Dormand-Prince (the same steps
// and states to the bit); on the stiff system it switches to ros34pw2 once the explicit step is
// held at the stability bound, and takes far fewer steps than dopri5 at the same tolerance.
TEST(automatic_method_switches_only_when_stiff) {
  const Oscillator osc;
  Solver a;
  a.method = Method::automatic;
  a.rtol = 1e-8;
  a.atol = 1e-10;
  Solver d = a;
  d.method = Method::dopri5;
  const double t1 = 20.0 * kPi;
  const Solution sa = integrate(osc, 0.0, 0.0, {1.0, 0.0}, t1, a, SaveAt{{}, 1}, {});
  const Solution sd = integrate(osc, 0.0, 0.0, {1.0, 0.0}, t1, d, SaveAt{{}, 1}, {});
  CHECK(sa.nswitch == 0 && sa.njev == 0);
  CHECK(sa.x == sd.x && sa.t == sd.t);
  const StiffLinear m;
  a.rtol = d.rtol = 1e-6;
  a.atol = d.atol = 1e-9;
  const Solution ta = integrate(m, 0.0, 0.0, kX0, 2.0, a, SaveAt{}, {{0, 0.0, 0}});
  const Solution td = integrate(m, 0.0, 0.0, kX0, 2.0, d, SaveAt{}, {{0, 0.0, 0}});
  NOTE("stiff system, rtol 1e-6: auto %ld steps (%ld switches, %ld Jacobians, error %.1e), dopri5 %ld", ta.naccept,
       ta.nswitch, ta.njev, max_abs_diff(ta.x_last, m.exact(kX0, 2.0)), td.naccept);
  CHECK(ta.status == Status::success);
  CHECK(ta.nswitch >= 1 && ta.implicit_last);
  CHECK(ta.naccept * 5 < td.naccept);
  CHECK(max_abs_diff(ta.x_last, m.exact(kX0, 2.0)) < 1e-4);
  CHECK(ta.t_event.size() == td.t_event.size());
  // A stiff state that has decayed to the tolerance's level and drives a slow one: still seen.
  const Decoupled dm;
  const Solution da = integrate(dm, 0.0, 0.0, {1.0, 0.0, 0.3}, 2.0, a, SaveAt{}, {});
  const Solution dd = integrate(dm, 0.0, 0.0, {1.0, 0.0, 0.3}, 2.0, d, SaveAt{}, {});
  NOTE("decoupled stiff state, rtol 1e-6: auto %ld steps (%ld switches), dopri5 %ld", da.naccept, da.nswitch,
       dd.naccept);
  CHECK(da.nswitch >= 1);
  CHECK(da.naccept * 3 < dd.naccept);
  for (std::size_t k = 0; k < ta.t_event.size() && k < td.t_event.size(); ++k)
    CHECK_CLOSE(ta.t_event[k], td.t_event[k], 1e-5);
}
