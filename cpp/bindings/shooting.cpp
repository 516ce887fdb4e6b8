// Binding of the shooting segment with its derivative (railhopf/shooting.hpp): arguments converted
// first, the GIL released for the integration, a signal's exception raised after it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "interrupt.hpp"
#include "railhopf/shooting.hpp"

namespace py = pybind11;
using railhopf::Model;

namespace {

// Result of shooting_segment(): numpy arrays made once, read as attributes.
struct PyShooting {
  py::array_t<double> x_end, jacobian;
  std::string status, message;
  long nfev = 0;
};

}  // namespace

void register_shooting(py::module_& m) {
  py::class_<PyShooting>(m, "ShootingResult", "Result of shooting_segment().")
      .def_readonly("x_end", &PyShooting::x_end, "state at tau, shape (n_states,); empty on failure")
      .def_readonly("jacobian", &PyShooting::jacobian,
                    "d x_end / d x0 (n, n), with the speed column d x_end / d V [state unit s/m] (n, n + 1); "
                    "shape (0, 0) without jacobian or on failure")
      .def_readonly("status", &PyShooting::status, "the integrator's status name")
      .def_readonly("message", &PyShooting::message)
      .def_readonly("nfev", &PyShooting::nfev, "right-hand side evaluations of the model");
  m.def(
      "shooting_segment",
      [](std::shared_ptr<Model> model, double V, std::vector<double> x0, double tau, int steps, bool jacobian,
         bool speed_column, std::vector<double> fd_step, int threads, const std::string& method) {
        const int n = model->n_states();
        if (static_cast<int>(x0.size()) != n)
          throw py::value_error("initial state has " + std::to_string(x0.size()) + " values, the model has " +
                                std::to_string(n) + " states");
        if (steps < 1 || !(tau > 0.0)) throw py::value_error("shooting_segment needs steps >= 1 and tau > 0");
        const int cols = jacobian ? n + (speed_column ? 1 : 0) : 0;
        if (jacobian && static_cast<int>(fd_step.size()) != cols)
          throw py::value_error("fd_step needs " + std::to_string(cols) + " values");
        railhopf::ShootingOptions opt;
        if (method == "ros34pw2") opt.method = railhopf::Method::ros34pw2;
        else if (method != "dopri5") throw py::value_error("unknown method '" + method + "' (dopri5 or ros34pw2)");
        opt.steps = steps;
        opt.jacobian = jacobian;
        opt.speed_column = speed_column;
        opt.fd_step = std::move(fd_step);
        opt.threads = threads;
        railhopf::ShootingResult r;
        {
          py::gil_scoped_release release;
          r = railhopf::shooting_segment(*model, V, x0, tau, opt);
        }
        railhopf_bindings::rethrow_pending();
        PyShooting d;
        d.x_end = py::array_t<double>(static_cast<py::ssize_t>(r.x_end.size()), r.x_end.data());
        const py::ssize_t rows = r.jac.empty() ? 0 : n, c = r.jac.empty() ? 0 : cols;
        d.jacobian = py::array_t<double>({rows, c});
        std::copy(r.jac.begin(), r.jac.end(), d.jacobian.mutable_data());
        d.status = railhopf::status_name(r.status);
        d.message = r.message;
        d.nfev = r.nfev;
        return d;
      },
      py::arg("model"), py::arg("V"), py::arg("x0"), py::arg("tau"), py::kw_only(), py::arg("steps"),
      py::arg("jacobian") = false, py::arg("speed_column") = false, py::arg("fd_step") = std::vector<double>{},
      py::arg("threads") = 1, py::arg("method") = "dopri5",
      "Fixed-step Dormand-Prince (or, method 'ros34pw2', Rosenbrock-W) flow over tau [s] in `steps` steps from x0 at speed V [m/s] (integrate()'s step "
      "loop); with `jacobian` its derivative d x_end / d x0, with `speed_column` also d x_end / d V: the "
      "derivative of the discrete flow by central differences of f along each stage's sensitivity (fd_step per "
      "column; ros34pw2: central differences of the flow), columns split over up to `threads` threads.");
}
