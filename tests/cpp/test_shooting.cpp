// The shooting segment (railhopf/shooting.hpp): its end state is the fixed-step integrator's (to the
// bit: the same step loop), its derivative the closed-form flow matrix of the harmonic oscillator,
// the same on 2 threads as on 1, and on a nonlinear model the central difference of two discrete
// flows; a failing model is a status.
#include <cmath>
#include <vector>

#include "harness.hpp"
#include "models.hpp"
#include "railhopf/integrate.hpp"
#include "railhopf/shooting.hpp"

using namespace railhopf;
using rh_test::Oscillator;

namespace {

// x' = y, y' = -x - x^3 + 0.1 V (a Duffing oscillator forced by the speed).
struct Duffing : Model {
  int n_states() const override { return 2; }
  void rhs(double, const double* x, double V, double* dx) const override {
    dx[0] = x[1];
    dx[1] = -x[0] - x[0] * x[0] * x[0] + 0.1 * V;
  }
};

}  // namespace

TEST(shooting_jacobian_is_the_flow_matrix_of_the_oscillator) {
  Oscillator m;
  ShootingOptions o;
  o.steps = 200;
  o.jacobian = true;
  o.speed_column = true;
  o.fd_step = {1e-6, 1e-6, 1e-6};
  const double tau = 1.3;
  const ShootingResult r = shooting_segment(m, 0.0, {0.5, -0.2}, tau, o);
  CHECK(r.status == Status::success);
  const double c = std::cos(tau), s = std::sin(tau);
  const double expect[2][3] = {{c, s, 0.0}, {-s, c, 0.0}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) CHECK_CLOSE(r.jac[i * 3 + j], expect[i][j], 1e-10);
  CHECK_CLOSE(r.x_end[0], 0.5 * c - 0.2 * s, 1e-10);
}

TEST(shooting_end_state_is_the_fixed_step_integrators_and_threads_agree) {
  Duffing m;
  Solver io;
  io.step = 2.0 / 150;
  const Solution sol = integrate(m, 3.0, 0.0, {0.4, 0.1}, 2.0, io, SaveAt{}, {});
  ShootingOptions o;
  o.steps = 150;
  o.jacobian = true;
  o.speed_column = true;
  o.fd_step = {1e-5, 1e-5, 1e-4};
  const ShootingResult one = shooting_segment(m, 3.0, {0.4, 0.1}, 2.0, o);
  o.threads = 2;
  const ShootingResult two = shooting_segment(m, 3.0, {0.4, 0.1}, 2.0, o);
  for (int i = 0; i < 2; ++i) CHECK(one.x_end[i] == sol.x_last[i]);  // integrate()'s step loop
  CHECK(one.nfev == sol.nfev * 7);  // the model at each stage, and at +/- each of 3 columns
  for (std::size_t k = 0; k < one.jac.size(); ++k) CHECK(one.jac[k] == two.jac[k]);
  // against central differences of the discrete flow in x0 and V
  ShootingOptions plain;
  plain.steps = 150;
  const double h = 1e-6;
  const double x0[2] = {0.4, 0.1};
  for (int j = 0; j < 3; ++j) {
    std::vector<double> xp(x0, x0 + 2), xm(x0, x0 + 2);
    double Vp = 3.0, Vm = 3.0;
    if (j < 2) xp[j] += h, xm[j] -= h;
    else Vp += h, Vm -= h;
    const ShootingResult a = shooting_segment(m, Vp, xp, 2.0, plain), b = shooting_segment(m, Vm, xm, 2.0, plain);
    for (int i = 0; i < 2; ++i) CHECK_CLOSE(one.jac[i * 3 + j], (a.x_end[i] - b.x_end[i]) / (2 * h), 1e-7);
  }
}

// A model that leaves its domain during the segment: a status, no end state, no Jacobian.
TEST(shooting_model_error_is_a_status) {
  struct Blowup : Model {
    int n_states() const override { return 1; }
    void rhs(double, const double* x, double, double* dx) const override {
      if (x[0] > 2.0) throw ModelDomainError("left the domain");
      dx[0] = 1.0;
    }
  } m;
  ShootingOptions o;
  o.steps = 50;
  o.jacobian = true;
  o.fd_step = {1e-6};
  const ShootingResult r = shooting_segment(m, 0.0, {0.0}, 5.0, o);
  CHECK(r.status == Status::model_error);
  CHECK(r.x_end.empty() && r.jac.empty());
}

// With ros34pw2 (stiff models): the derivative by central differences of the W-method's flow is
// the oscillator's closed-form flow matrix to the method's O(h^3) error, on 2 threads the same as
// on 1, and the end state is integrate()'s fixed ros34pw2 steps.
TEST(shooting_with_ros34pw2_matches_the_flow_matrix) {
  Oscillator m;
  ShootingOptions o;
  o.steps = 400;
  o.jacobian = true;
  o.speed_column = true;
  o.fd_step = {1e-5, 1e-5, 1e-5};
  o.method = Method::ros34pw2;
  const double tau = 1.3;
  const ShootingResult r = shooting_segment(m, 0.0, {0.5, -0.2}, tau, o);
  CHECK(r.status == Status::success);
  const double c = std::cos(tau), s = std::sin(tau);
  const double expect[2][3] = {{c, s, 0.0}, {-s, c, 0.0}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) CHECK_CLOSE(r.jac[i * 3 + j], expect[i][j], 1e-7);
  Solver io;
  io.method = Method::ros34pw2;
  io.step = tau / 400;
  const Solution sol = integrate(m, 0.0, 0.0, {0.5, -0.2}, tau, io, SaveAt{}, {});
  for (int i = 0; i < 2; ++i) CHECK(r.x_end[i] == sol.x_last[i]);
  o.threads = 2;
  const ShootingResult two = shooting_segment(m, 0.0, {0.5, -0.2}, tau, o);
  for (std::size_t k = 0; k < r.jac.size(); ++k) CHECK(two.jac[k] == r.jac[k]);
}
