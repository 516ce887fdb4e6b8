// Bindings of the contact sources (railhopf/contact/*.hpp) as the submodule railhopf._core.contact.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "railhopf/contact/source.hpp"
#include "railhopf/contact/spline.hpp"

namespace py = pybind11;
using namespace railhopf::contact;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

SplineBoundary parse_boundary(const std::string& name) {
  if (name == "not-a-knot") return SplineBoundary::not_a_knot;
  if (name == "natural") return SplineBoundary::natural;
  throw py::value_error("unknown spline boundary '" + name + "': expected not-a-knot or natural");
}

std::vector<double> to_vector(const Array& a, const char* what) {
  if (a.ndim() != 1) throw py::value_error(std::string(what) + " must be one-dimensional");
  return std::vector<double>(a.data(), a.data() + a.size());
}

// rows of a 2-D array (k, n) as k vectors
std::vector<std::vector<double>> to_rows(const Array& a, const char* what) {
  if (a.ndim() != 2) throw py::value_error(std::string(what) + " must be two-dimensional (columns, points)");
  std::vector<std::vector<double>> rows(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) rows[i].assign(a.data(i, 0), a.data(i, 0) + a.shape(1));
  return rows;
}

// Vectorised lookup: every quantity as an array over y, plus status (0 ok, 1 out of range; NaN there).
py::dict lookup(const ContactSource& src, const Array& y_in) {
  const auto y = to_vector(y_in, "y");
  const std::size_t n = y.size();
  const char* names[] = {"roll_rad", "r_left_m", "r_right_m", "delta_left_rad", "delta_right_rad", "contact_left_m",
                         "contact_right_m", "normal_left_N", "normal_right_N", "a_left_m", "b_left_m", "a_right_m",
                         "b_right_m", "c11_left", "c22_left", "c23_left", "c33_left", "c11_right", "c22_right",
                         "c23_right", "c33_right"};
  constexpr std::size_t kq = sizeof(names) / sizeof(names[0]);
  std::vector<Array> out;
  std::vector<double*> ptr;
  for (std::size_t q = 0; q < kq; ++q) {
    out.emplace_back(static_cast<py::ssize_t>(n));
    ptr.push_back(out.back().mutable_data());
  }
  py::array_t<int> status(static_cast<py::ssize_t>(n));
  int* st = status.mutable_data();
  {
    // all Python objects are converted above; the loop touches only C++ memory
    py::gil_scoped_release release;
    ContactState s;
    for (std::size_t i = 0; i < n; ++i) {
      const bool ok = src.evaluate(y[i], s) == ContactStatus::ok;
      st[i] = ok ? 0 : 1;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      const WheelContact& l = s.left;
      const WheelContact& r = s.right;
      const double v[kq] = {s.roll, l.radius, r.radius, l.angle, r.angle, l.position, r.position, l.normal_force,
                            r.normal_force, l.a, l.b, r.a, r.b, l.c11, l.c22, l.c23, l.c33, r.c11, r.c22, r.c23, r.c33};
      for (std::size_t q = 0; q < kq; ++q) ptr[q][i] = ok ? v[q] : nan;
    }
  }
  py::dict d;
  d["y_m"] = Array(y_in);
  for (std::size_t q = 0; q < kq; ++q) d[names[q]] = out[q];
  d["status"] = status;
  return d;
}

void put_wheel(py::dict& d, const std::string& sfx, const WheelContact& w) {
  d[py::str("r" + sfx + "_m")] = w.radius;
  d[py::str("delta" + sfx + "_rad")] = w.angle;
  d[py::str("contact" + sfx + "_m")] = w.position;
  d[py::str("normal" + sfx + "_N")] = w.normal_force;
  d[py::str("a" + sfx + "_m")] = w.a;
  d[py::str("b" + sfx + "_m")] = w.b;
  d[py::str("c11" + sfx)] = w.c11;
  d[py::str("c22" + sfx)] = w.c22;
  d[py::str("c23" + sfx)] = w.c23;
  d[py::str("c33" + sfx)] = w.c33;
}

// Nanoseconds per evaluate() over n displacements sweeping [y0, y1] back and forth.
double benchmark(const ContactSource& src, long n, double y0, double y1) {
  py::gil_scoped_release release;
  ContactState s;
  double sink = 0.0;
  const double step = (y1 - y0) / 997.0;
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < n; ++i) {
    const double y = y0 + step * static_cast<double>((i * 389) % 998);
    src.evaluate(y, s);
    sink += s.left.radius + s.right.angle;
  }
  const auto stop = std::chrono::steady_clock::now();
  if (sink == 42.0) py::print("");  // keeps the loop from being optimised away
  return std::chrono::duration<double, std::nano>(stop - start).count() / static_cast<double>(n);
}

}  // namespace

void register_contact(py::module_& m) {
  auto c = m.def_submodule("contact", "Wheel-rail contact sources: tables (C2 splines), polynomial fits, linear cone");

  py::class_<SplineSet>(c, "SplineSet", "Cubic C2 splines of several columns over shared knots.")
      .def(py::init([](const Array& x, const Array& columns, const std::string& boundary) {
             return SplineSet(to_vector(x, "x"), to_rows(columns, "columns"), parse_boundary(boundary));
           }),
           py::arg("x"), py::arg("columns"), py::arg("boundary") = "not-a-knot")
      .def("__call__",
           [](const SplineSet& s, const Array& x_in) {
             const auto x = to_vector(x_in, "x");
             py::array_t<double> out({static_cast<py::ssize_t>(x.size()), static_cast<py::ssize_t>(s.columns())});
             double* o = out.mutable_data();
             for (std::size_t i = 0; i < x.size(); ++i) s.eval(x[i], o + i * s.columns());
             return out;
           },
           py::arg("x"), "Values, shape (len(x), columns); no range check (extrapolates the end cubics).")
      .def("derivative",
           [](const SplineSet& s, std::size_t column, const Array& x_in) {
             const auto x = to_vector(x_in, "x");
             py::array_t<double> out(static_cast<py::ssize_t>(x.size()));
             for (std::size_t i = 0; i < x.size(); ++i) out.mutable_data()[i] = s.derivative(column, x[i]);
             return out;
           },
           py::arg("column"), py::arg("x"));

  py::class_<ContactSource, std::shared_ptr<ContactSource>>(c, "ContactSource",
                                                            "Contact quantities of both wheels against y [m].")
      .def_property_readonly("y_min", &ContactSource::y_min)
      .def_property_readonly("y_max", &ContactSource::y_max)
      .def("lookup", &lookup, py::arg("y"),
           "Dict of arrays over y (names as in contact tables) and 'status' (0 ok, 1 outside the range: NaN).")
      .def("at",
           [](const ContactSource& s, double y) {
             ContactState st = s.at(y);
             py::dict d;
             d["roll_rad"] = st.roll;
             put_wheel(d, "_left", st.left);
             put_wheel(d, "_right", st.right);
             return d;
           },
           py::arg("y"), "Quantities at one y as a dict; ModelDomainError (a ValueError) outside the range.")
      .def("benchmark", &benchmark, py::arg("n"), py::arg("y0"), py::arg("y1"),
           "Mean time [ns] of one lookup over n lookups in a C++ loop sweeping [y0, y1].");

  py::class_<TableContact, ContactSource, std::shared_ptr<TableContact>>(c, "TableContact")
      .def(py::init([](const Array& y, const Array& roll, const Array& left, std::optional<Array> right,
                       const std::string& boundary, std::optional<Array> left_patches,
                       std::optional<Array> right_patches) {
             std::optional<std::vector<std::vector<double>>> r;
             if (right) r = to_rows(*right, "right");
             std::vector<std::vector<double>> lp, rp;
             if (left_patches) lp = to_rows(*left_patches, "left_patches");
             if (right_patches) rp = to_rows(*right_patches, "right_patches");
             try {
               return std::make_shared<TableContact>(to_vector(y, "y"), to_vector(roll, "roll"), to_rows(left, "left"),
                                                     r, parse_boundary(boundary), lp, rp);
             } catch (const std::invalid_argument& e) {
               throw py::value_error(e.what());
             }
           }),
           py::arg("y"), py::arg("roll"), py::arg("left"), py::arg("right") = py::none(),
           py::arg("boundary") = "not-a-knot", py::arg("left_patches") = py::none(),
           py::arg("right_patches") = py::none(),
           "left/right: arrays (10, n) of r, delta, contact, normal, a, b, c11, c22, c23, c33; right=None: symmetric. "
           "left_patches/right_patches (a table that keeps the patches apart): arrays (30, n), the same quantities "
           "of each of three patch slots in turn (right_patches only with right).")
      .def_property_readonly("symmetric", &TableContact::symmetric)
      .def_property_readonly("patches", &TableContact::patches)
      .def_property_readonly("has_roll", &TableContact::has_roll);

  py::class_<ContactMechanics>(c, "ContactMechanics")
      .def(py::init([](double a, double b, double c11, double c22, double c23, double c33, double axle_load) {
             return ContactMechanics{a, b, c11, c22, c23, c33, axle_load};
           }),
           py::arg("a"), py::arg("b"), py::arg("c11"), py::arg("c22"), py::arg("c23"), py::arg("c33"),
           py::arg("axle_load"))
      .def_readonly("a", &ContactMechanics::a)
      .def_readonly("b", &ContactMechanics::b)
      .def_readonly("axle_load", &ContactMechanics::axle_load);

  py::class_<PolynomialContact, ContactSource, std::shared_ptr<PolynomialContact>>(c, "PolynomialContact")
      .def(py::init([](std::vector<double> p, std::vector<double> q, double t0, double e0, ContactMechanics mech,
                       double y0, double y1) {
             try {
               return std::make_shared<PolynomialContact>(std::move(p), std::move(q), t0, e0, mech, y0, y1);
             } catch (const std::invalid_argument& e) {
               throw py::value_error(e.what());
             }
           }),
           py::arg("radius_coefficients"), py::arg("tan_difference_coefficients"), py::arg("tan_delta0"),
           py::arg("half_distance"), py::arg("mechanics"), py::arg("y_min"), py::arg("y_max"));

  c.def(
      "linear_cone",
      [](double r0, double conicity, double delta0, double tan_slope, double e0, ContactMechanics mech, double y0,
         double y1) { return std::make_shared<PolynomialContact>(linear_cone(r0, conicity, delta0, tan_slope, e0, mech, y0, y1)); },
      py::arg("r0"), py::arg("conicity"), py::arg("delta0"), py::arg("tan_slope"), py::arg("half_distance"),
      py::arg("mechanics"), py::arg("y_min"), py::arg("y_max"));
}
