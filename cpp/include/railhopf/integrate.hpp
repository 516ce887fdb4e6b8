// ODE integration: explicit Runge-Kutta methods given as data (a Butcher tableau) and the
// linearly implicit Rosenbrock-W method ROS34PW2 for stiff systems (railhopf/rosenbrock.hpp), one
// step loop shared by them, with an adaptive step-size controller (methods with an embedded error
// estimate: Dormand-Prince 5(4), ROS34PW2) and a fixed-step path (any method: classical
// Runge-Kutta 4), dense output and event location on it.
//
// The design follows scipy.integrate's explicit Runge-Kutta solvers (a tableau and a step
// function). References: Dormand & Prince, J. Comput. Appl. Math. 6 (1980) 19-26; Hairer, Norsett
// & Wanner, Solving ODEs I, 2nd ed., sec. II.1 (tableaux), II.4 (step-size control), II.6 (dense
// output of DOPRI5).
#pragma once

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "railhopf/interrupt.hpp"
#include "railhopf/model.hpp"
#include "railhopf/roots.hpp"
#include "railhopf/rosenbrock.hpp"

namespace railhopf {

// The kernel's step limit: an integration that takes more steps (accepted and rejected) ends with
// the status max_steps_reached. Every caller uses it unless it passes its own max_steps.
constexpr long kMaxSteps = 100'000'000;

enum class Status {
  success = 0,
  step_size_underflow = 1,
  non_finite_state = 2,
  max_steps_reached = 3,
  model_error = 4,
  interrupted = 5,
};

inline const char* status_name(Status s) {
  switch (s) {
    case Status::success: return "success";
    case Status::step_size_underflow: return "step_size_underflow";
    case Status::non_finite_state: return "non_finite_state";
    case Status::max_steps_reached: return "max_steps_reached";
    case Status::model_error: return "model_error";
    case Status::interrupted: return "interrupted";
  }
  return "unknown";
}

// An explicit Runge-Kutta method with s stages k_1..k_s; k_{s+1} = f(t + h, x_new) is the first
// stage of the next step (evaluated by the step loop, used by the error estimate and the dense
// output).
struct Tableau {
  const char* name;
  int stages;                          // s
  std::vector<double> c;               // nodes c_i (s)
  std::vector<std::vector<double>> a;  // a_ij, row i with i entries (s rows)
  std::vector<double> b;               // weights of the propagated solution (s)
  std::vector<double> e;               // error weights b_j - b^_j on k_1..k_{s+1} (s + 1); empty: none
  int error_order = 0;                 // order of the embedded solution: the step scales as err^(-1/(q+1))
  std::vector<double> dense;           // fifth-order term of DOPRI5's dense output on k_1..k_{s+1}; empty: cubic Hermite
};

// Dormand & Prince (1980), 5th-order solution propagated, 4th-order embedded; dense output
// coefficients of Hairer, Norsett & Wanner (dopri5, contd5).
inline const Tableau& dormand_prince54() {
  static const Tableau t{
      "dopri5",
      6,
      {0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0},
      {{},
       {1.0 / 5},
       {3.0 / 40, 9.0 / 40},
       {44.0 / 45, -56.0 / 15, 32.0 / 9},
       {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
       {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656}},
      {35.0 / 384, 0.0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84},
      {71.0 / 57600, 0.0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200, 22.0 / 525, -1.0 / 40},
      4,
      {-12715105075.0 / 11282082432.0, 0.0, 87487479700.0 / 32700410799.0, -10690763975.0 / 1880347072.0,
       701980252875.0 / 199316789632.0, -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0}};
  return t;
}

// Classical Runge-Kutta 4 (no error estimate: fixed steps only).
inline const Tableau& classical_rk4() {
  static const Tableau t{"rk4",
                         4,
                         {0.0, 0.5, 0.5, 1.0},
                         {{}, {0.5}, {0.0, 0.5}, {0.0, 0.0, 1.0}},
                         {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6},
                         {},
                         0,
                         {}};
  return t;
}

// dopri5 and rk4: explicit; ros34pw2: linearly implicit (stiff systems, the Jacobian by forward
// differences, cubic Hermite dense output); automatic: adaptive steps that start with dopri5 and
// switch between the two as the stiffness asks (StiffnessSwitch).
enum class Method { dopri5 = 0, rk4 = 1, ros34pw2 = 2, automatic = 3 };

inline bool is_rosenbrock(Method m) { return m == Method::ros34pw2; }

// The rule of Method::automatic, on the product h rho of the accepted step h and the spectral
// radius rho of the Jacobian, against Dormand-Prince's stability bound, about 3.3 on the negative
// real axis. On dopri5, h rho is Hairer's estimate from the two stages at t + h,
// h |k7 - k6| / |x7 - x6| (Hairer & Wanner, Solving ODEs II, sec. IV.2, automatic stiffness
// detection, as in their code dopri5; here in the error norm's weights): after 15 accepted steps with h rho > 3.0, within 10 % of the bound (the count cleared by
// 6 steps below it), the step size is held by stability, not accuracy, and the integration goes on
// with ros34pw2. On ros34pw2, rho is the power iteration's on the Jacobian it holds: after 15
// accepted steps in a row with h rho < 1.5 the explicit method would be stable at twice these
// steps, and the integration goes back to dopri5 (the gap between 3.0 and 1.5 keeps the two from
// alternating).
struct StiffnessSwitch {
  static constexpr double kToImplicit = 3.0, kToExplicit = 1.5;
  static constexpr int kSteps = 15, kClear = 6;
  int above = 0, below = 0;
  // After an accepted step with h rho = hr on the current method; true: switch.
  bool on_explicit(double hr) {
    if (hr > kToImplicit) {
      below = 0;
      if (++above >= kSteps) return reset();
    } else if (++below >= kClear) {
      above = 0;
    }
    return false;
  }
  bool on_implicit(double hr) {
    if (hr < kToExplicit) {
      if (++below >= kSteps) return reset();
    } else {
      below = 0;
    }
    return false;
  }
  bool reset() {
    above = below = 0;
    return true;
  }
};

// The explicit method's tableau (an explicit method only).
inline const Tableau& tableau(Method m) { return m == Method::rk4 ? classical_rk4() : dormand_prince54(); }

inline const char* method_name(Method m) {
  return m == Method::automatic ? "auto" : is_rosenbrock(m) ? ros34pw2().name : tableau(m).name;
}

inline bool has_error_estimate(Method m) { return m != Method::rk4; }

// How to integrate: the method, its error tolerances (adaptive steps) or its fixed step, and the
// step limit.
struct Solver {
  Method method = Method::dopri5;
  double rtol = 1e-8;
  double atol = 1e-10;
  double step = 0.0;        // [s] > 0: fixed steps of this size (required by a method without error estimate)
  double first_step = 0.0;  // [s] adaptive: 0 automatic
  double max_step = std::numeric_limits<double>::infinity();  // [s] adaptive
  long max_steps = kMaxSteps;
};

// What a solution stores: the states at the sorted times t [s] (dense output); without t, every
// every-th step with the start and the last step; with neither (every = 0) the state reached only.
struct SaveAt {
  std::vector<double> t;
  int every = 0;
};

// Zero crossing of x[state] - value; direction +1 rising, -1 falling, 0 both.
struct Event {
  int state = 0;
  double value = 0.0;
  int direction = 0;
};

struct Solution {
  int n = 0;
  std::vector<double> t;       // output times
  std::vector<double> x;       // output states, row-major (t.size() x n)
  std::vector<double> t_event; // event times
  std::vector<double> x_event; // states at events, row-major
  std::vector<int> event_direction;  // +1 rising, -1 falling
  Status status = Status::success;
  std::string message = "integration finished";
  long nfev = 0, naccept = 0, nreject = 0;
  long njev = 0;     // Jacobians formed (ros34pw2; their n evaluations each are counted in nfev)
  long nswitch = 0;  // switches between dopri5 and ros34pw2 (automatic)
  bool implicit_last = false;  // the last step was ros34pw2's
  double t_last = 0.0;
  std::vector<double> x_last;
};

namespace detail {

inline bool all_finite(const std::vector<double>& v) {
  for (double a : v)
    if (!std::isfinite(a)) return false;
  return true;
}

// sum_j w_j k_j[i] over the non-zero weights, left to right.
inline double weighted(const std::vector<double>& w, const std::vector<std::vector<double>>& k, int i) {
  double acc = 0.0;
  for (size_t j = 0; j < w.size(); ++j)
    if (w[j] != 0.0) acc += w[j] * k[j][i];
  return acc;
}

}  // namespace detail

// One step of size h from (t, x) with k[0] = f(t, x): the stages k[1..s-1] and the propagated
// solution xn (tmp: scratch).
template <class F>
void rk_step(const Tableau& tab, F&& f, double t, const std::vector<double>& x, double h,
             std::vector<std::vector<double>>& k, std::vector<double>& tmp, std::vector<double>& xn) {
  const int n = static_cast<int>(x.size());
  for (int s = 1; s < tab.stages; ++s) {
    // A row with one weight scales the step first, (h a_s0) k_0, as the 1980 coefficients are
    // usually coded (and the golden results were computed).
    if (tab.a[s].size() == 1)
      for (int i = 0; i < n; ++i) tmp[i] = x[i] + h * tab.a[s][0] * k[0][i];
    else
      for (int i = 0; i < n; ++i) tmp[i] = x[i] + h * detail::weighted(tab.a[s], k, i);
    f(t + tab.c[s] * h, tmp, k[s]);
  }
  for (int i = 0; i < n; ++i) xn[i] = x[i] + h * detail::weighted(tab.b, k, i);
}

// Integration from t0 to t1 (t1 > t0) by opt.method: adaptive steps (opt.step = 0, a method with an
// error estimate) or fixed steps of opt.step; the states stored as `save` says. Events are located
// on the dense output by the Illinois method to ~1e-13 relative in t.
inline Solution integrate(const Model& model, double V, double t0, const std::vector<double>& x0, double t1,
                          const Solver& opt, const SaveAt& save, const std::vector<Event>& events) {
  const bool automatic = opt.method == Method::automatic;
  bool implicit = is_rosenbrock(opt.method);  // the current method (automatic: switched by `stiffness`)
  const Tableau& tab = tableau(implicit || automatic ? Method::dopri5 : opt.method);
  const bool fixed = opt.step > 0.0;
  if (!fixed && !has_error_estimate(opt.method))
    throw std::invalid_argument(std::string(method_name(opt.method)) + " has no error estimate: give a fixed step");
  if (fixed && automatic) throw std::invalid_argument("the automatic method takes adaptive steps: no fixed step");
  const int n = model.n_states();
  int s = implicit ? 1 : tab.stages;  // k[s] = f(t + h, xn)
  Solution sol;
  sol.n = n;
  std::vector<double> x(x0), xn(n), tmp(n), xe(n), r1(n), r2(n), r3(n), r4(n), r5(n, 0.0), err_w(n, 0.0);
  std::unique_ptr<WStepper> w;  // the Rosenbrock-W stepper (implicit)
  if (implicit || automatic) w = std::make_unique<WStepper>(ros34pw2(), n);
  std::vector<std::vector<double>> k(tab.stages + 1, std::vector<double>(n));
  StiffnessSwitch stiffness;
  double t = t0;
  auto f = [&](double tt, const std::vector<double>& xx, std::vector<double>& out) {
    model.rhs(tt, xx.data(), V, out.data());
    ++sol.nfev;
  };
  const std::vector<double>& t_eval = save.t;
  const bool steps_saved = t_eval.empty() && save.every > 0;
  auto push = [&](double tt, const std::vector<double>& xx) {
    sol.t.push_back(tt);
    sol.x.insert(sol.x.end(), xx.begin(), xx.end());
  };
  auto finish = [&](Status st, const std::string& msg) {
    if (t_eval.empty() && !steps_saved) push(t, x);
    sol.status = st;
    sol.message = msg;
    sol.t_last = t;
    sol.x_last = x;
    sol.njev = w ? w->jacobians() : 0;
    sol.implicit_last = implicit;
    return sol;
  };
  auto at_t = [&] { return " at t = " + number_text(t); };

  try {
    f(t, x, k[0]);
    if (!detail::all_finite(k[0])) return finish(Status::non_finite_state, "non-finite derivative" + at_t());
    double h = fixed ? opt.step : opt.first_step;
    const long fixed_steps = fixed ? static_cast<long>(std::ceil((t1 - t0) / opt.step - 1e-9)) : 0;
    if (!fixed && h <= 0.0) {  // initial step (Hairer et al., sec. II.4)
      double d0 = 0, d1 = 0;
      for (int i = 0; i < n; ++i) {
        const double sc = opt.atol + opt.rtol * std::fabs(x[i]);
        d0 += (x[i] / sc) * (x[i] / sc);
        d1 += (k[0][i] / sc) * (k[0][i] / sc);
      }
      d0 = std::sqrt(d0 / n);
      d1 = std::sqrt(d1 / n);
      h = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
      h = std::min(h, t1 - t0);
    }
    if (!fixed) h = std::min(h, opt.max_step);
    size_t next_eval = 0;
    while (next_eval < t_eval.size() && t_eval[next_eval] < t0) ++next_eval;
    if (steps_saved) push(t, x);
    else if (next_eval < t_eval.size() && t_eval[next_eval] == t0) { push(t, x); ++next_eval; }

    std::vector<double> gprev(events.size());
    for (size_t e = 0; e < events.size(); ++e) gprev[e] = x[events[e].state] - events[e].value;

    // Step-size control (Hairer et al. II.4): PI controller, exponents over q + 1.
    constexpr double safety = 0.9, fac_min = 0.2, fac_max = 10.0;
    double p = (implicit ? w->method().error_order : tab.error_order) + 1.0;
    std::string last_domain_error;
    double err_prev = 1e-4;
    bool rejected_last = false;
    StopCheck stop;
    while (fixed ? sol.naccept < fixed_steps : t < t1) {
      if (stop()) return finish(Status::interrupted, "interrupted" + at_t());
      if (sol.naccept + sol.nreject >= opt.max_steps)
        return finish(Status::max_steps_reached, "maximum number of steps reached" + at_t());
      double t_new;
      if (fixed) {
        h = std::min(opt.step, t1 - t);
        t_new = sol.naccept + 1 == fixed_steps ? t1 : t0 + (sol.naccept + 1) * opt.step;
      } else {
        const double hmin = 16.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(t));
        if (h < hmin) return finish(Status::step_size_underflow, "step size underflow" + at_t());
        if (t + h > t1 || t + 1.01 * h >= t1) h = t1 - t;
        t_new = t + h;
      }

      // A stage that leaves the model's domain (e.g. a trial state outside a contact table) is
      // a rejected adaptive step; if the step size then underflows, or the step is fixed, the
      // model's message is reported. An accepted step never evaluates the model outside its domain.
      try {
        if (implicit) {
          if (w->jacobian_due(rejected_last)) w->form_jacobian(f, t, x, k[0]);
          w->step(f, t, x, k[0], h, xn, err_w);
        } else {
          rk_step(tab, f, t, x, h, k, tmp, xn);
        }
        if (fixed && !detail::all_finite(xn)) {
          t = t_new;
          x = xn;
          return finish(Status::non_finite_state, "non-finite state" + at_t());
        }
        f(t_new, xn, k[s]);
      } catch (const ModelDomainError& e) {
        last_domain_error = e.what();
        if (fixed) return finish(Status::model_error, last_domain_error + " (at t = " + number_text(t) + " s)");
        ++sol.nreject;
        rejected_last = true;
        h *= 0.25;
        const double hmin_next = 16.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(t));
        if (h < hmin_next) return finish(Status::model_error, last_domain_error + " (at t = " + number_text(t) + " s)");
        continue;
      }

      double err = 0.0;
      if (!fixed) {
        bool finite = true;
        for (int i = 0; i < n; ++i) {
          const double sc = opt.atol + opt.rtol * std::max(std::fabs(x[i]), std::fabs(xn[i]));
          const double ei = (implicit ? err_w[i] : h * detail::weighted(tab.e, k, i)) / sc;
          err += ei * ei;
          finite = finite && std::isfinite(xn[i]) && std::isfinite(k[s][i]);
        }
        err = std::sqrt(err / n);
        if (!finite) err = std::numeric_limits<double>::infinity();
        if (err > 1.0) {
          ++sol.nreject;
          rejected_last = true;
          h *= std::isfinite(err) ? std::max(fac_min, safety * std::pow(err, -1.0 / p)) : fac_min;
          continue;
        }
      }
      ++sol.naccept;
      if (implicit) w->accepted();
      bool switch_method = false;
      if (automatic && implicit) {
        switch_method = stiffness.on_implicit(h * w->spectral_radius());
      } else if (automatic) {  // Hairer's estimate from the stages 6 (state tmp) and 7 (xn), both at t + h
        double num = 0.0, den = 0.0;  // in the error norm's scaling, so that small stiff states count
        for (int i = 0; i < n; ++i) {
          const double sc = opt.atol + opt.rtol * std::max(std::fabs(x[i]), std::fabs(xn[i]));
          num += std::pow((k[s][i] - k[s - 1][i]) / sc, 2);
          den += std::pow((xn[i] - tmp[i]) / sc, 2);
        }
        switch_method = den > 0.0 && stiffness.on_explicit(h * std::sqrt(num / den));
      }
      // Dense output on [t, t_new]: DOPRI5's contd5, or the cubic Hermite interpolant (r5 = 0);
      // formed only for output times or events.
      const bool dense_used = !t_eval.empty() || !events.empty();
      for (int i = 0; i < n && dense_used; ++i) {
        r1[i] = x[i];
        r2[i] = xn[i] - x[i];
        r3[i] = h * k[0][i] - r2[i];
        r4[i] = r2[i] - h * k[s][i] - r3[i];
        r5[i] = !implicit && !tab.dense.empty() ? h * detail::weighted(tab.dense, k, i) : 0.0;
      }
      auto dense = [&](double tt, std::vector<double>& out) {
        const double th = (tt - t) / h, th1 = 1.0 - th;
        for (int i = 0; i < n; ++i) out[i] = r1[i] + th * (r2[i] + th1 * (r3[i] + th * (r4[i] + th1 * r5[i])));
      };
      for (size_t e = 0; e < events.size(); ++e) {
        const Event& ev = events[e];
        const double g0 = gprev[e], g1 = xn[ev.state] - ev.value;
        const bool rising = g0 < 0.0 && g1 >= 0.0, falling = g0 > 0.0 && g1 <= 0.0;
        if ((rising && ev.direction >= 0) || (falling && ev.direction <= 0)) {
          const Bracket br = illinois(
              [&](double tc) {
                dense(tc, xe);
                return xe[ev.state] - ev.value;
              },
              {t, t_new, g0, g1}, 1e-13 * std::max(1.0, std::fabs(t_new)));
          const double te = 0.5 * (br.a + br.b);
          dense(te, xe);
          sol.t_event.push_back(te);
          sol.x_event.insert(sol.x_event.end(), xe.begin(), xe.end());
          sol.event_direction.push_back(rising ? 1 : -1);
        }
        gprev[e] = g1;
      }
      const bool last = fixed ? sol.naccept == fixed_steps : !(t_new < t1);
      if (steps_saved) {
        if (sol.naccept % save.every == 0 || last) push(t_new, xn);
      } else {
        while (next_eval < t_eval.size() && t_eval[next_eval] <= t_new) {
          dense(t_eval[next_eval], xe);
          push(t_eval[next_eval], xe);
          ++next_eval;
        }
      }
      t = t_new;
      x.swap(xn);
      k[0].swap(k[s]);
      if (!fixed) {
        double fac = safety * std::pow(std::max(err, 1e-10), -0.7 / p) * std::pow(err_prev, 0.4 / p);
        fac = std::clamp(fac, fac_min, fac_max);
        if (rejected_last) fac = std::min(fac, 1.0);
        rejected_last = false;
        err_prev = std::max(err, 1e-4);
        h = std::min(h * fac, opt.max_step);
      }
      if (switch_method) {  // k[0] = f(t, x) serves either method
        implicit = !implicit;
        if (implicit) w->expire();
        s = implicit ? 1 : tab.stages;
        p = (implicit ? w->method().error_order : tab.error_order) + 1.0;
        err_prev = 1e-4;
        ++sol.nswitch;
      }
    }
  } catch (const ModelDomainError& e) {
    return finish(Status::model_error, e.what());
  } catch (const Interrupted&) {
    return finish(Status::interrupted, "interrupted" + at_t());
  } catch (const std::exception& e) {
    return finish(Status::model_error, e.what());
  }
  return finish(Status::success, "integration finished");
}

}  // namespace railhopf
