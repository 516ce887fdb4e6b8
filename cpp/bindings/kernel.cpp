// Bindings of the model interface, the integrators and the linear-stability functions.
//
// Every function converts its Python arguments to C++ values first and only then releases
// the GIL: from there on nothing touches a Python object, except PythonModel::rhs, which
// re-acquires the GIL for each call.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "interrupt.hpp"
#include "railhopf/integrate.hpp"
#include "railhopf/linear.hpp"
#include "railhopf/model.hpp"

namespace py = pybind11;
using railhopf::Model;

namespace {

// A model whose right-hand side is a Python callable rhs(t, x, V) -> array (numpy plugins).
class PythonModel : public Model {
 public:
  PythonModel(int n, py::function fn) : n_(n), fn_(std::move(fn)) {}
  ~PythonModel() override {
    py::gil_scoped_acquire gil;
    fn_ = py::function();
  }
  int n_states() const override { return n_; }
  bool thread_safe() const override { return false; }
  void rhs(double t, const double* x, double V, double* dx) const override {
    py::gil_scoped_acquire gil;
    py::array_t<double> xa(n_, x);
    py::object out;
    try {
      out = fn_(t, xa, V);
    } catch (py::error_already_set& e) {
      if (!e.matches(PyExc_KeyboardInterrupt)) throw;
      e.restore();  // re-raised by rethrow_pending() when the kernel call returns
      throw railhopf::Interrupted();
    }
    auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(out);
    if (!arr || arr.size() != n_)
      throw railhopf::ModelDomainError("Python right-hand side must return an array of " + std::to_string(n_) +
                                       " values");
    const double* d = arr.data();
    for (int i = 0; i < n_; ++i) dx[i] = d[i];
  }

 private:
  int n_;
  py::function fn_;
};

py::array_t<double> to_array(const std::vector<double>& v, py::ssize_t rows, py::ssize_t cols) {
  py::array_t<double> a({rows, cols});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// Result of integrate(): numpy arrays made once, read as attributes.
struct PySolution {
  py::array_t<double> t, x, t_event, x_event, x_last;
  py::array_t<int> event_direction;
  std::string status, message;
  long nfev = 0, naccept = 0, nreject = 0, njev = 0, nswitch = 0;
  double t_last = 0.0;
  py::object interrupt = py::none();
};

PySolution to_python(const railhopf::Solution& s) {
  PySolution d;
  const auto n = static_cast<py::ssize_t>(s.n);
  d.t = py::array_t<double>(static_cast<py::ssize_t>(s.t.size()), s.t.data());
  d.x = to_array(s.x, static_cast<py::ssize_t>(s.t.size()), n);
  d.t_event = py::array_t<double>(static_cast<py::ssize_t>(s.t_event.size()), s.t_event.data());
  d.x_event = to_array(s.x_event, static_cast<py::ssize_t>(s.t_event.size()), n);
  d.event_direction = py::array_t<int>(static_cast<py::ssize_t>(s.event_direction.size()), s.event_direction.data());
  d.status = railhopf::status_name(s.status);
  d.message = s.message;
  d.nfev = s.nfev;
  d.naccept = s.naccept;
  d.nreject = s.nreject;
  d.njev = s.njev;
  d.nswitch = s.nswitch;
  d.t_last = s.t_last;
  d.x_last = py::array_t<double>(n, s.x_last.data());
  return d;
}

// The solution of a long integration; a signal's exception is raised, or with keep_partial
// returned as `interrupt` beside the solution so far.
PySolution interruptible_result(const railhopf::Solution& sol, bool keep_partial) {
  if (!keep_partial || !PyErr_Occurred()) {
    railhopf_bindings::rethrow_pending();
    return to_python(sol);
  }
  py::error_already_set pending;  // fetches and clears the pending exception
  PySolution d = to_python(sol);
  d.interrupt = pending.value();
  return d;
}

struct PyCriticalSpeed {
  std::string status, message;
  double speed = 0.0;
  std::complex<double> eigenvalue;
  Eigen::VectorXcd mode;
  long evaluations = 0;
};

PyCriticalSpeed to_python(const railhopf::CriticalSpeed& r) {
  static const char* names[] = {"found", "no_instability", "unstable_at_vmin", "numerical_failure", "interrupted"};
  PyCriticalSpeed d;
  d.status = names[static_cast<int>(r.status)];
  d.message = r.message;
  d.speed = r.speed;
  d.eigenvalue = r.eigenvalue;
  d.mode = r.mode;
  d.evaluations = r.evaluations;
  return d;
}

void check_search(double vmin, double vmax, double scan_step, double tol) {
  if (!(vmax > vmin) || !(scan_step > 0.0) || !(tol > 0.0))
    throw py::value_error("critical_speed needs vmax > vmin, scan_step > 0 and tol > 0");
}

struct PyEigensystem {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;
};

std::vector<double> state_vector(const Model& m, const std::vector<double>& x0) {
  if (static_cast<int>(x0.size()) != m.n_states())
    throw py::value_error("initial state has " + std::to_string(x0.size()) + " values, the model has " +
                          std::to_string(m.n_states()) + " states");
  return x0;
}

using railhopf::method_name;

railhopf::Solver make_solver(const std::string& method, double rtol, double atol, double step, double first_step,
                             double max_step, long max_steps) {
  railhopf::Solver s;
  if (method == "dopri5") s.method = railhopf::Method::dopri5;
  else if (method == "rk4") s.method = railhopf::Method::rk4;
  else if (method == "ros34pw2") s.method = railhopf::Method::ros34pw2;
  else if (method == "auto") s.method = railhopf::Method::automatic;
  else throw py::value_error("unknown method '" + method + "' (dopri5, ros34pw2, auto or rk4)");
  if (!(rtol > 0.0 && atol > 0.0)) throw py::value_error("rtol and atol must be positive");
  if (!(step >= 0.0 && std::isfinite(step))) throw py::value_error("step must be 0 (adaptive) or a positive time");
  if (s.method == railhopf::Method::automatic && step > 0.0)
    throw py::value_error("method 'auto' takes adaptive steps: no fixed step");
  if (!railhopf::has_error_estimate(s.method) && !(step > 0.0))
    throw py::value_error(method + " has no error estimate: give a fixed step > 0");
  if (!(first_step >= 0.0) || !(max_step > 0.0)) throw py::value_error("first_step >= 0 and max_step > 0 required");
  if (max_steps < 1) throw py::value_error("max_steps must be at least 1");
  s.rtol = rtol;
  s.atol = atol;
  s.step = step;
  s.first_step = first_step;
  s.max_step = max_step;
  s.max_steps = max_steps;
  return s;
}

py::tuple solver_state(const railhopf::Solver& s) {
  return py::make_tuple(method_name(s.method), s.rtol, s.atol, s.step, s.first_step, s.max_step, s.max_steps);
}

railhopf::SaveAt make_save_at(std::optional<std::vector<double>> t, std::optional<int> every) {
  if (t && every) throw py::value_error("SaveAt takes t or every, not both");
  railhopf::SaveAt s;
  if (t) {
    if (!std::is_sorted(t->begin(), t->end())) throw py::value_error("SaveAt: the times t must be sorted");
    s.t = std::move(*t);
  }
  if (every) {
    if (*every < 1) throw py::value_error("SaveAt: every must be at least 1");
    s.every = *every;
  }
  return s;
}

railhopf::Event make_event(int state, double value, int direction) {
  if (state < 0) throw py::value_error("Event: state must be a state index >= 0");
  if (direction < -1 || direction > 1) throw py::value_error("Event: direction must be +1, -1 or 0");
  return railhopf::Event{state, value, direction};
}

// The integrator's inputs as values: Solver, SaveAt, Event (each immutable, comparable, picklable).
void register_solver_types(py::module_& m) {
  const railhopf::Solver d;
  py::class_<railhopf::Solver>(m, "Solver",
                               "How to integrate: method 'dopri5' (adaptive Dormand-Prince 5(4) to rtol/atol, or fixed "
                               "steps of `step` [s]), 'ros34pw2' (linearly implicit Rosenbrock-W of order 3 for "
                               "stiff systems, adaptive or fixed), 'auto' (adaptive, dopri5 switching to ros34pw2 and back "
                               "when the step is held by stability, not accuracy: docs/integrators.md) or 'rk4' "
                               "(classical Runge-Kutta 4, fixed `step` required); "
                               "first_step, max_step [s] of the adaptive steps (first_step 0: automatic); max_steps: "
                               "the step limit (accepted and rejected), MAX_STEPS unless given.")
      .def(py::init(&make_solver), py::kw_only(), py::arg("method") = method_name(d.method), py::arg("rtol") = d.rtol,
           py::arg("atol") = d.atol, py::arg("step") = d.step, py::arg("first_step") = d.first_step,
           py::arg("max_step") = d.max_step, py::arg("max_steps") = d.max_steps)
      .def_property_readonly("method", [](const railhopf::Solver& s) { return std::string(method_name(s.method)); })
      .def_readonly("rtol", &railhopf::Solver::rtol)
      .def_readonly("atol", &railhopf::Solver::atol)
      .def_readonly("step", &railhopf::Solver::step, "[s] fixed step, 0: adaptive")
      .def_readonly("first_step", &railhopf::Solver::first_step, "[s] 0: automatic")
      .def_readonly("max_step", &railhopf::Solver::max_step, "[s]")
      .def_readonly("max_steps", &railhopf::Solver::max_steps)
      .def("__eq__", [](const railhopf::Solver& a, const railhopf::Solver& b) {
        return solver_state(a).equal(solver_state(b));
      })
      .def("__repr__", [](const railhopf::Solver& s) {
        return "Solver(method='" + std::string(method_name(s.method)) + "', rtol=" + railhopf::number_text(s.rtol) +
               ", atol=" + railhopf::number_text(s.atol) + ", step=" + railhopf::number_text(s.step) +
               ", first_step=" + railhopf::number_text(s.first_step) + ", max_step=" +
               railhopf::number_text(s.max_step) + ", max_steps=" + std::to_string(s.max_steps) + ")";
      })
      .def(py::pickle(&solver_state, [](const py::tuple& t) {
        return make_solver(t[0].cast<std::string>(), t[1].cast<double>(), t[2].cast<double>(), t[3].cast<double>(),
                           t[4].cast<double>(), t[5].cast<double>(), t[6].cast<long>());
      }));

  py::class_<railhopf::SaveAt>(m, "SaveAt",
                               "What integrate() stores: the states at the sorted times t [s] (dense output), or "
                               "every `every`-th step with the start and the last, or (neither given) the state "
                               "reached only.")
      .def(py::init(&make_save_at), py::kw_only(), py::arg("t") = py::none(), py::arg("every") = py::none())
      .def_property_readonly("t", [](const railhopf::SaveAt& s) {
        return py::array_t<double>(static_cast<py::ssize_t>(s.t.size()), s.t.data());
      }, "[s] output times (empty: steps or the state reached)")
      .def_readonly("every", &railhopf::SaveAt::every, "every every-th step is stored; 0: not steps")
      .def("__eq__", [](const railhopf::SaveAt& a, const railhopf::SaveAt& b) { return a.t == b.t && a.every == b.every; })
      .def("__repr__", [](const railhopf::SaveAt& s) {
        if (!s.t.empty()) return "SaveAt(t=<" + std::to_string(s.t.size()) + " times>)";
        return s.every > 0 ? "SaveAt(every=" + std::to_string(s.every) + ")" : std::string("SaveAt()");
      })
      .def(py::pickle([](const railhopf::SaveAt& s) { return py::make_tuple(s.t, s.every); },
                      [](const py::tuple& t) {
                        railhopf::SaveAt s;
                        s.t = t[0].cast<std::vector<double>>();
                        s.every = t[1].cast<int>();
                        return s;
                      }));

  py::class_<railhopf::Event>(m, "Event",
                              "Zero crossing of x[state] - value: direction +1 rising, -1 falling, 0 both.")
      .def(py::init(&make_event), py::kw_only(), py::arg("state"), py::arg("value") = 0.0, py::arg("direction") = 0)
      .def_readonly("state", &railhopf::Event::state, "state index")
      .def_readonly("value", &railhopf::Event::value, "[the state's unit]")
      .def_readonly("direction", &railhopf::Event::direction, "+1 rising, -1 falling, 0 both")
      .def("__eq__", [](const railhopf::Event& a, const railhopf::Event& b) {
        return a.state == b.state && a.value == b.value && a.direction == b.direction;
      })
      .def("__repr__", [](const railhopf::Event& e) {
        return "Event(state=" + std::to_string(e.state) + ", value=" + railhopf::number_text(e.value) +
               ", direction=" + std::to_string(e.direction) + ")";
      })
      .def(py::pickle([](const railhopf::Event& e) { return py::make_tuple(e.state, e.value, e.direction); },
                      [](const py::tuple& t) { return make_event(t[0].cast<int>(), t[1].cast<double>(), t[2].cast<int>()); }));
}

}  // namespace

void register_kernel(py::module_& m) {
  railhopf::interrupt_hook().store(&railhopf_bindings::python_signal_pending);
  m.def("request_stop", &railhopf::request_stop, py::arg("stop") = true,
        "Ask running kernel calls (any thread) to stop; request_stop(False) clears the request.");
  py::class_<Model, std::shared_ptr<Model>>(m, "Model", "A first-order model dx/dt = f(t, x; V) with bound parameters.")
      .def_property_readonly("n_states", &Model::n_states)
      .def(
          "rhs",
          [](const Model& self, double t, std::vector<double> x, double V) {
            x = state_vector(self, x);
            std::vector<double> dx(x.size());
            self.rhs(t, x.data(), V, dx.data());
            return py::array_t<double>(static_cast<py::ssize_t>(dx.size()), dx.data());
          },
          py::arg("t"), py::arg("x"), py::arg("V"), "Right-hand side f(t, x; V).")
      .def("equilibrium",
           [](const Model& self, double V) {
             const auto x = railhopf::equilibrium_state(self, V);
             return py::array_t<double>(static_cast<py::ssize_t>(x.size()), x.data());
           })
      .def_property_readonly("thread_safe", &Model::thread_safe)
      .def_property_readonly("output_names", &Model::output_names,
                             "Names (with units) of the derived outputs of outputs().")
      .def(
          "outputs",
          [](const Model& self, py::array_t<double, py::array::c_style | py::array::forcecast> t,
             py::array_t<double, py::array::c_style | py::array::forcecast> X, double V) {
            const auto names = self.output_names();
            const py::ssize_t m = t.size(), n = self.n_states(), k = static_cast<py::ssize_t>(names.size());
            if (X.ndim() != 2 || X.shape(0) != m || X.shape(1) != n)
              throw py::value_error("outputs: X must have shape (len(t), n_states)");
            py::array_t<double> out({m, k});
            const double *tp = t.data(), *xp = X.data();
            double* op = out.mutable_data();
            {
              py::gil_scoped_release release;
              for (py::ssize_t i = 0; i < m; ++i) self.outputs(tp[i], xp + i * n, V, op + i * k);
            }
            return out;
          },
          py::arg("t"), py::arg("X"), py::arg("V"), "Derived outputs along a time history, shape (len(t), n_outputs).");

  py::class_<PythonModel, Model, std::shared_ptr<PythonModel>>(m, "PythonModel",
                                                                "Model from a Python callable rhs(t, x, V).")
      .def(py::init<int, py::function>(), py::arg("n_states"), py::arg("rhs"));

  py::class_<railhopf::CFunctionModel, Model, std::shared_ptr<railhopf::CFunctionModel>>(
      m, "CFunctionModel", "Model from a C function exported in a PyCapsule named 'railhopf.rhs_v1'.")
      .def(py::init([](py::capsule cap, int n, std::vector<double> params) {
             if (std::string(cap.name() ? cap.name() : "") != "railhopf.rhs_v1")
               throw py::value_error("capsule must be named 'railhopf.rhs_v1'");
             auto fn = reinterpret_cast<railhopf::rhs_c_fn>(cap.get_pointer());
             return std::make_shared<railhopf::CFunctionModel>(fn, n, std::move(params));
           }),
           py::arg("capsule"), py::arg("n_states"), py::arg("parameters"));

  py::class_<PySolution>(m, "Solution", "Result of integrate().")
      .def_readonly("t", &PySolution::t, "output times [s], shape (m,)")
      .def_readonly("x", &PySolution::x, "states at the output times, shape (m, n_states)")
      .def_readonly("t_event", &PySolution::t_event, "event times [s]")
      .def_readonly("x_event", &PySolution::x_event, "states at the events, shape (len(t_event), n_states)")
      .def_readonly("event_direction", &PySolution::event_direction, "+1 rising, -1 falling, per event")
      .def_readonly("status", &PySolution::status,
                    "success, step_size_underflow, non_finite_state, max_steps_reached, model_error or interrupted")
      .def_readonly("message", &PySolution::message)
      .def_readonly("nfev", &PySolution::nfev, "right-hand side evaluations")
      .def_readonly("naccept", &PySolution::naccept, "accepted steps")
      .def_readonly("nreject", &PySolution::nreject, "rejected steps")
      .def_readonly("njev", &PySolution::njev, "Jacobians formed (ros34pw2; their evaluations are in nfev)")
      .def_readonly("nswitch", &PySolution::nswitch, "switches between dopri5 and ros34pw2 (method 'auto')")
      .def_readonly("t_last", &PySolution::t_last, "time reached [s]")
      .def_readonly("x_last", &PySolution::x_last, "state reached")
      .def_readonly("interrupt", &PySolution::interrupt,
                    "with keep_partial: the exception a signal handler raised, else None")
      .def("__repr__", [](const PySolution& s) {
        return "Solution(status='" + s.status + "', t_last=" + railhopf::number_text(s.t_last) +
               ", points=" + std::to_string(s.t.size()) + ", nfev=" + std::to_string(s.nfev) + ")";
      });

  m.attr("MAX_STEPS") = railhopf::kMaxSteps;
  register_solver_types(m);
  m.def(
      "integrate",
      [](std::shared_ptr<Model> model, double V, double t0, std::vector<double> x0, double t1,
         const railhopf::Solver& solver, const railhopf::SaveAt& save_at, const std::vector<railhopf::Event>& events,
         bool keep_partial) {
        x0 = state_vector(*model, x0);
        if (!(t1 > t0)) throw py::value_error("t1 must be after t0");
        for (const auto& e : events)
          if (e.state >= model->n_states())
            throw py::value_error("event state " + std::to_string(e.state) + " out of range (the model has " +
                                  std::to_string(model->n_states()) + " states)");
        railhopf::Solution sol;
        {
          py::gil_scoped_release release;
          sol = railhopf::integrate(*model, V, t0, x0, t1, solver, save_at, events);
        }
        return interruptible_result(sol, keep_partial);
      },
      py::arg("model"), py::arg("V"), py::arg("t0"), py::arg("x0"), py::arg("t1"), py::kw_only(),
      py::arg("solver") = railhopf::Solver{}, py::arg("save_at") = railhopf::SaveAt{},
      py::arg("events") = std::vector<railhopf::Event>{}, py::arg("keep_partial") = false,
      "Integrate from t0 to t1 [s] at speed V [m/s] by `solver`, storing the states `save_at` says (default: "
      "the state reached only); `events`: zero crossings located on the dense output. On a signal the "
      "handler's exception is raised, or with keep_partial the solution so far is returned with status "
      "'interrupted' and the exception as `interrupt`.");

  m.def(
      "jacobian",
      [](std::shared_ptr<Model> model, double V, std::vector<double> x, double t) {
        x = state_vector(*model, x);
        py::gil_scoped_release release;
        return Eigen::MatrixXd(railhopf::jacobian(*model, V, x, t));
      },
      py::arg("model"), py::arg("V"), py::arg("x"), py::kw_only(), py::arg("t") = 0.0,
      "Jacobian df/dx at (t, x; V) by Richardson-extrapolated central differences, shape (n, n).");

  py::class_<PyEigensystem>(m, "Eigensystem", "Result of eigen().")
      .def_readonly("values", &PyEigensystem::values, "eigenvalues [1/s], shape (n,)")
      .def_readonly("vectors", &PyEigensystem::vectors, "right eigenvectors as columns, shape (n, n)");
  m.def(
      "eigen",
      [](std::shared_ptr<Model> model, double V) {
        PyEigensystem r;
        {
          py::gil_scoped_release release;
          Eigen::EigenSolver<Eigen::MatrixXd> es(
              railhopf::jacobian(*model, V, railhopf::equilibrium_state(*model, V)), true);
          r.values = es.eigenvalues();
          r.vectors = es.eigenvectors();
        }
        return r;
      },
      py::arg("model"), py::arg("V"), "Eigenvalues and right eigenvectors of the Jacobian at the equilibrium.");

  py::class_<PyCriticalSpeed>(m, "CriticalSpeedResult", "Result of critical_speed().")
      .def_readonly("status", &PyCriticalSpeed::status,
                    "found, no_instability, unstable_at_vmin, numerical_failure or interrupted")
      .def_readonly("message", &PyCriticalSpeed::message)
      .def_readonly("speed", &PyCriticalSpeed::speed, "[m/s], NaN unless found")
      .def_readonly("eigenvalue", &PyCriticalSpeed::eigenvalue, "[1/s] crossing eigenvalue, Im >= 0")
      .def_readonly("mode", &PyCriticalSpeed::mode, "right eigenvector, largest component 1")
      .def_readonly("evaluations", &PyCriticalSpeed::evaluations, "eigenvalue problems solved");
  m.def(
      "critical_speed",
      [](std::shared_ptr<Model> model, double vmin, double vmax, double scan_step, double tol) {
        check_search(vmin, vmax, scan_step, tol);
        railhopf::CriticalSpeed r;
        {
          py::gil_scoped_release release;
          r = railhopf::critical_speed(*model, vmin, vmax, scan_step, tol);
        }
        railhopf_bindings::rethrow_pending();
        return to_python(r);
      },
      py::arg("model"), py::arg("vmin"), py::arg("vmax"), py::kw_only(), py::arg("scan_step"), py::arg("tol"),
      "Lowest speed in [vmin, vmax] [m/s] where an eigenvalue crosses into the right half-plane: scanned in "
      "steps of scan_step [m/s], refined by the Illinois method to tol [m/s].");
  m.def(
      "critical_speeds",
      [](const std::vector<std::shared_ptr<Model>>& models, double vmin, double vmax, double scan_step, double tol,
         int threads) {
        check_search(vmin, vmax, scan_step, tol);
        if (threads < 1) throw py::value_error("critical_speeds needs threads >= 1");
        const std::vector<std::shared_ptr<const Model>> shared(models.begin(), models.end());
        std::vector<railhopf::CriticalSpeed> rs;
        {
          py::gil_scoped_release release;  // the models are converted; the threads touch no Python object
          rs = railhopf::critical_speeds(shared, vmin, vmax, scan_step, tol, threads);
        }
        railhopf_bindings::rethrow_pending();
        std::vector<PyCriticalSpeed> out;
        out.reserve(rs.size());
        for (const auto& r : rs) out.push_back(to_python(r));
        return out;
      },
      py::arg("models"), py::arg("vmin"), py::arg("vmax"), py::kw_only(), py::arg("scan_step"), py::arg("tol"),
      py::arg("threads") = 1,
      "critical_speed of every model (its speed and crossing eigenvalue, no mode) on up to `threads` threads "
      "(one for models that are not thread-safe), "
      "the GIL released: the results in the order of `models`, each equal to critical_speed's, whatever the "
      "number of threads. A signal stops every thread before its next model and is raised.");
}
