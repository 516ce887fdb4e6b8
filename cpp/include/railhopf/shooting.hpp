// A shooting segment for periodic orbits: the fixed-step Dormand-Prince flow x(tau) of x' = f(t, x; V)
// from x0, and optionally its derivative with respect to x0 (and V), in one call. With the
// Rosenbrock-W method (ShootingOptions::method = ros34pw2, stiff models) the flow is that
// method's fixed steps and its derivative the central difference of the flow itself, column by
// column (x0 +- fd_step e_c, V +- fd_step for the speed column): also the derivative of the
// discrete map the residual evaluates, to O(fd_step^2).
//
// The derivative is that of the discrete flow itself (internal numerical differentiation, Bock 1981):
// each stage's sensitivity dK_s = f_x(X_s) dX_s is the central difference of f along the stage's
// sensitivity column, dX_s = S + h sum_j a_sj dK_j, so the result is, to the O(eps^2) error of the
// difference quotient, the exact Jacobian of the map the residual evaluates and Newton's method on
// it converges quadratically. Those are the stages of the system (x, S) whose right-hand side is f
// and the central differences along S (detail::Sensitivities): integrate() runs it, with the same
// step loop and tableau as any other integration. The columns are split over up to `threads`
// threads (a thread-safe model); each thread also integrates the base trajectory, identical on
// every thread, so there is no synchronisation per step.
//
// References: H. G. Bock, Numerical treatment of inverse problems in chemical reaction kinetics, in
// Modelling of Chemical Reaction Systems, Springer (1981) 102-125 (internal numerical differentiation);
// Dormand & Prince, J. Comput. Appl. Math. 6 (1980) 19-26.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "railhopf/integrate.hpp"
#include "railhopf/model.hpp"

namespace railhopf {

struct ShootingOptions {
  int steps = 100;                  // fixed Dormand-Prince steps over [0, tau] (steps of tau / steps [s])
  bool jacobian = false;            // also the derivative d x(tau) / d x0
  bool speed_column = false;        // and d x(tau) / d V (with jacobian)
  std::vector<double> fd_step;      // difference step per column (n, or n + 1 with speed_column) [state unit, m/s]
  int threads = 1;                  // at most this many threads (1 for a model that is not thread-safe)
  Method method = Method::dopri5;   // dopri5 or ros34pw2 (fixed steps either way)
};

struct ShootingResult {
  int n = 0, columns = 0;
  std::vector<double> x_end;        // x(tau)
  std::vector<double> jac;          // row-major (n x columns): d x(tau) / d (x0, V); empty without jacobian
  Status status = Status::success;
  std::string message = "integration finished";
  long nfev = 0;
};

namespace detail {

// The flow x' = f(t, x; V) with q sensitivity columns S_c (columns c0 .. c0 + q - 1 of d x / d (x0, V)):
// states (x, S_0, .., S_{q-1}), S_c' = (f(x + e S_c; V + dv) - f(x - e S_c; V - dv)) / (2 e) with
// e = fd_step[c0 + c] and dv = e for the speed column (index n), else 0.
class Sensitivities : public Model {
 public:
  Sensitivities(const Model& model, int c0, int q, const std::vector<double>& fd_step)
      : model_(model), n_(model.n_states()), c0_(c0), q_(q), fd_step_(fd_step), xp_(n_), xm_(n_), fp_(n_), fm_(n_) {}
  int n_states() const override { return n_ * (1 + q_); }
  bool thread_safe() const override { return false; }  // scratch vectors
  void rhs(double t, const double* y, double V, double* dy) const override {
    model_.rhs(t, y, V, dy);
    for (int c = 0; c < q_; ++c) {
      const int col = c0_ + c;
      const double e = fd_step_[col], dv = col == n_ ? e : 0.0;
      const double* S = y + static_cast<size_t>(c + 1) * n_;
      for (int i = 0; i < n_; ++i) {
        xp_[i] = y[i] + e * S[i];
        xm_[i] = y[i] - e * S[i];
      }
      model_.rhs(t, xp_.data(), V + dv, fp_.data());
      model_.rhs(t, xm_.data(), V - dv, fm_.data());
      double* out = dy + static_cast<size_t>(c + 1) * n_;
      for (int i = 0; i < n_; ++i) out[i] = (fp_[i] - fm_[i]) / (2.0 * e);
    }
  }

 private:
  const Model& model_;
  int n_, c0_, q_;
  const std::vector<double>& fd_step_;
  mutable std::vector<double> xp_, xm_, fp_, fm_;
};

// Integrates the base trajectory and the sensitivity columns [c0, c1) (c1 == c0: base only).
// jac_out: row-major n x total columns, only the columns [c0, c1) written.
// The ros34pw2 form of shooting_part: the flow, and the columns [c0, c1) by central differences of it.
inline ShootingResult shooting_part_differenced(const Model& model, double V, const std::vector<double>& x0,
                                                double tau, const ShootingOptions& opt, int c0, int c1, int total,
                                                std::vector<double>& jac_out) {
  const int n = model.n_states();
  Solver solver;
  solver.method = Method::ros34pw2;
  solver.step = tau / opt.steps;
  ShootingResult r;
  r.n = n;
  auto flow = [&](const std::vector<double>& x, double v, std::vector<double>& out) {
    const Solution sol = integrate(model, v, 0.0, x, tau, solver, SaveAt{}, {});
    r.nfev += sol.nfev;
    if (sol.status != Status::success && r.status == Status::success) {
      r.status = sol.status;
      r.message = sol.message;
    }
    out = sol.x_last;
  };
  flow(x0, V, r.x_end);
  std::vector<double> xp(x0), xm(x0), fp, fm;
  for (int c = c0; c < c1 && r.status == Status::success; ++c) {
    const double e = opt.fd_step[c];
    if (c < n) {
      xp[c] = x0[c] + e;
      xm[c] = x0[c] - e;
    }
    flow(xp, c < n ? V : V + e, fp);
    flow(xm, c < n ? V : V - e, fm);
    if (c < n) xp[c] = xm[c] = x0[c];
    for (int i = 0; i < n && r.status == Status::success; ++i)
      jac_out[static_cast<size_t>(i) * total + c] = (fp[i] - fm[i]) / (2.0 * e);
  }
  if (r.status != Status::success) r.x_end.clear();
  return r;
}

inline ShootingResult shooting_part(const Model& model, double V, const std::vector<double>& x0, double tau,
                                    const ShootingOptions& opt, int c0, int c1, int total, std::vector<double>& jac_out) {
  if (is_rosenbrock(opt.method)) return shooting_part_differenced(model, V, x0, tau, opt, c0, c1, total, jac_out);
  const int n = model.n_states(), q = c1 - c0;
  const Sensitivities flow(model, c0, q, opt.fd_step);
  std::vector<double> y0(static_cast<size_t>(n) * (1 + q), 0.0);
  std::copy(x0.begin(), x0.end(), y0.begin());
  for (int c = 0; c < q; ++c)
    if (c0 + c < n) y0[static_cast<size_t>(c + 1) * n + c0 + c] = 1.0;
  Solver solver;
  solver.step = tau / opt.steps;
  const Solution sol = integrate(flow, V, 0.0, y0, tau, solver, SaveAt{}, {});
  ShootingResult r;
  r.n = n;
  r.nfev = sol.nfev * (1 + 2 * q);
  r.status = sol.status;
  r.message = sol.message;
  if (sol.status != Status::success) return r;
  r.x_end.assign(sol.x_last.begin(), sol.x_last.begin() + n);
  for (int c = 0; c < q; ++c)
    for (int i = 0; i < n; ++i)
      jac_out[static_cast<size_t>(i) * total + c0 + c] = sol.x_last[static_cast<size_t>(c + 1) * n + i];
  return r;
}

}  // namespace detail

// The segment's end state and, with opt.jacobian, its derivative (see the file comment).
inline ShootingResult shooting_segment(const Model& model, double V, const std::vector<double>& x0, double tau,
                                       const ShootingOptions& opt) {
  const int n = model.n_states();
  const int total = opt.jacobian ? n + (opt.speed_column ? 1 : 0) : 0;
  if (static_cast<int>(x0.size()) != n) throw std::invalid_argument("x0 has the wrong length");
  if (opt.steps < 1 || !(tau > 0.0)) throw std::invalid_argument("shooting needs steps >= 1 and tau > 0");
  if (opt.jacobian && static_cast<int>(opt.fd_step.size()) != total)
    throw std::invalid_argument("fd_step needs one value per column (" + std::to_string(total) + ")");
  std::vector<double> jac(static_cast<size_t>(n) * total, 0.0);
  const int threads = model.thread_safe() ? std::max(1, std::min(opt.threads, total)) : 1;
  std::vector<int> bounds(threads + 1);
  for (int p = 0; p <= threads; ++p) bounds[p] = total * p / threads;
  std::vector<ShootingResult> parts(threads);
  std::vector<std::thread> pool;
  for (int p = 1; p < threads; ++p)
    pool.emplace_back([&, p] { parts[p] = detail::shooting_part(model, V, x0, tau, opt, bounds[p], bounds[p + 1], total, jac); });
  parts[0] = detail::shooting_part(model, V, x0, tau, opt, bounds[0], bounds[1], total, jac);
  for (auto& th : pool) th.join();
  ShootingResult r = parts[0];
  for (int p = 1; p < threads; ++p) {
    r.nfev += parts[p].nfev;
    if (r.status == Status::success && parts[p].status != Status::success) {
      r.status = parts[p].status;
      r.message = parts[p].message;
    }
  }
  r.columns = total;
  if (r.status == Status::success) r.jac = std::move(jac);
  return r;
}

}  // namespace railhopf
