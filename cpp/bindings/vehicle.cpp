// Bindings of the generic multibody vehicle (railhopf/vehicle/assembler.hpp): built from the plain
// lists and dicts that src/railhopf/models/vehicle.py makes of a validated vehicle description.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "railhopf/vehicle/assembler.hpp"

namespace py = pybind11;
using railhopf::vehicle::Assembler;
using railhopf::vehicle::Vec3;

namespace {

Vec3 vec3(const py::handle& h) {
  const auto v = h.cast<std::vector<double>>();
  if (v.size() != 3) throw py::value_error("expected 3 components");
  return {v[0], v[1], v[2]};
}

railhopf::vehicle::Body body_of(const py::dict& d) {
  railhopf::vehicle::Body b;
  b.name = d["name"].cast<std::string>();
  b.mass = d["mass"].cast<double>();
  const auto I = d["inertia"].cast<std::vector<double>>();
  if (I.size() != 9) throw py::value_error("body " + b.name + ": inertia needs 9 components");
  for (int i = 0; i < 9; ++i) b.inertia[i] = I[i];
  b.cg = vec3(d["cg"]);
  const auto free = d["free"].cast<std::vector<bool>>();
  if (free.size() != 6) throw py::value_error("body " + b.name + ": free needs 6 flags");
  for (int i = 0; i < 6; ++i) b.free[i] = free[i];
  b.wheelset = d["wheelset"].cast<int>();
  if (d.contains("parent")) {  // a link (docs/vehicles.md, "Links")
    b.parent = d["parent"].cast<int>();
    b.pivot = vec3(d["pivot"]);
    b.axis = d["axis"].cast<int>();
  }
  return b;
}

railhopf::vehicle::Element element_of(const py::dict& d) {
  railhopf::vehicle::Element e;
  e.name = d["name"].cast<std::string>();
  e.kind = static_cast<railhopf::vehicle::ElementKind>(d["kind"].cast<int>());
  e.body_a = d["body_a"].cast<int>();
  e.body_b = d["body_b"].cast<int>();
  e.ra = vec3(d["ra"]);
  e.rb = vec3(d["rb"]);
  e.n = vec3(d["n"]);
  e.k = vec3(d["k"]);
  e.c = vec3(d["c"]);
  e.F0 = d["F0"].cast<double>();
  e.v0 = d["v0"].cast<double>();
  e.c2 = d["c2"].cast<double>();
  e.table.x = d["table_x"].cast<std::vector<double>>();
  e.table.f = d["table_f"].cast<std::vector<double>>();
  return e;
}

}  // namespace

void register_vehicle(py::module_& m) {
  py::class_<Assembler, railhopf::Model, std::shared_ptr<Assembler>> cls(
      m, "Vehicle", "A multibody vehicle assembled from a description (docs/vehicles.md).");
  cls.attr("takes_track") = true;
  cls.def(py::init([](const py::list& bodies, const py::list& wheelsets, const py::list& elements,
                       const py::dict& wheel_rail, std::vector<std::shared_ptr<railhopf::contact::ContactSource>> src,
                       const py::list& accelerations, double bogie_mass) {
             std::vector<railhopf::vehicle::AccelerationOutput> acc;
             for (const auto& h : accelerations) {
               const auto d = h.cast<py::dict>();
               acc.push_back({d["name"].cast<std::string>(), d["body"].cast<int>(), vec3(d["r"]), d["axis"].cast<int>()});
             }
             std::vector<railhopf::vehicle::Body> b;
             for (const auto& h : bodies) b.push_back(body_of(h.cast<py::dict>()));
             std::vector<railhopf::vehicle::Wheelset> w;
             for (const auto& h : wheelsets) {
               const auto d = h.cast<py::dict>();
               railhopf::vehicle::Wheelset ws;
               ws.body = d["body"].cast<int>();
               ws.source = d["source"].cast<int>();
               ws.linear = d.contains("linear") && d["linear"].cast<bool>();
               if (ws.linear) {
                 ws.law.lam = d["lam"].cast<double>(), ws.law.a = d["a"].cast<double>();
                 ws.law.r0 = d["r0"].cast<double>(), ws.law.WA = d["WA"].cast<double>();
                 ws.law.f = {d["f11"].cast<double>(), d["f12"].cast<double>(), d["f22"].cast<double>(),
                             d["f33"].cast<double>()};
               }
               if (d.contains("static_load")) {  // z and roll free: its wheels' normal contact
                 const auto Q0 = d["static_load"].cast<std::vector<double>>();
                 if (Q0.size() != 2) throw py::value_error("static_load needs the left and right wheel loads");
                 ws.load.static_load[0] = Q0[0], ws.load.static_load[1] = Q0[1];
                 ws.load.E = d["E"].cast<double>(), ws.load.nu = d["nu"].cast<double>();
                 ws.load.static_approach = d["static_approach"].cast<double>();
                 ws.load.load_limit = d["load_limit"].cast<double>();
               }
               w.push_back(ws);
             }
             std::vector<railhopf::vehicle::Element> e;
             for (const auto& h : elements) e.push_back(element_of(h.cast<py::dict>()));
             railhopf::vehicle::WheelRail wr;
             wr.G = wheel_rail["G"].cast<double>();
             wr.mu = wheel_rail["mu"].cast<double>();
             wr.creep = railhopf::creep::law_of(wheel_rail["creep"].cast<double>());
             wr.spin = wheel_rail["spin"].cast<double>();
             wr.gyroscopic = wheel_rail["gyroscopic"].cast<bool>();
             if (wheel_rail.contains("track")) {  // the moving track's vertical column under each wheel
               const auto t = wheel_rail["track"].cast<py::dict>();
               wr.moving_track = true;
               wr.track.rail_mass = t["mr"].cast<double>(), wr.track.sleeper_mass = t["ms"].cast<double>();
               wr.track.pad_stiffness = t["kpad"].cast<double>(), wr.track.pad_damping = t["cpad"].cast<double>();
               wr.track.ballast_stiffness = t["kbal"].cast<double>();
               wr.track.ballast_damping = t["cbal"].cast<double>();
             }
             std::vector<std::shared_ptr<const railhopf::contact::ContactSource>> sources(src.begin(), src.end());
             try {
               auto model = std::make_shared<Assembler>(std::move(b), std::move(w), std::move(e), wr,
                                                        std::move(sources), std::move(acc));
               model->bogie_mass = bogie_mass;
               return model;
             } catch (const std::invalid_argument& ex) {
               throw railhopf::ModelDomainError(std::string("vehicle: ") + ex.what());
             }
           }),
           py::arg("bodies"), py::arg("wheelsets"), py::arg("elements"), py::arg("wheel_rail"), py::arg("sources"),
           py::arg("accelerations") = py::list(), py::arg("bogie_mass") = std::numeric_limits<double>::quiet_NaN())
      .def_readonly("bogie_mass", &Assembler::bogie_mass,
                    "Mass of one bogie, its frame, links and wheelsets [kg] (EN 14363's m_b; NaN: no frame).")
      .def_property_readonly("n_coordinates", &Assembler::n_coordinates)
      .def_property_readonly("n_internal", &Assembler::n_internal)
      .def("static_approaches", &Assembler::static_approaches, py::arg("wheelset"),
           "Penetrations [m] of the left and right wheel of a wheelset at their static loads (0, 0: z and roll held).")
      .def("carries_load", &Assembler::carries_load, py::arg("wheelset"),
           "Whether the wheelset's z and roll are free (its wheels on their normal contact).")
      .def_property_readonly("r0", &Assembler::centred_rolling_radius, "Centred rolling radius of the first wheelset [m].")
      .def(
          "element_forces",
          [](const Assembler& self, const std::vector<double>& pos, const std::vector<double>& vel) {
            const auto Q = self.element_forces(pos, vel);
            return py::array_t<double>(static_cast<py::ssize_t>(Q.size()), Q.data());
          },
          py::arg("positions"), py::arg("rates"),
          "Generalised forces [N, N m] of the elements on every body's x y z roll pitch yaw at the given positions "
          "and rates (6 per body; a link's rotation relative to its parent in slot 3 + axis); series elements act as "
          "their dampers alone.")
      .def(
          "mass_matrix",
          [](const Assembler& self) {
            const auto M = self.mass_matrix();
            const auto n = static_cast<py::ssize_t>(6 * self.bodies().size());
            return py::array_t<double>({n, n}, M.data());
          },
          "The mass matrix [kg, kg m, kg m^2] in the coordinates of element_forces (6 per body; a link's rotation "
          "in slot 3 + axis, its other rows and columns zero).")
      .def(
          "gravity_forces",
          [](const Assembler& self, double g) {
            const auto Q = self.gravity_forces(g);
            return py::array_t<double>(static_cast<py::ssize_t>(Q.size()), Q.data());
          },
          py::arg("g"), "Generalised gravity forces [N, N m] in the coordinates of element_forces.")
      .def(
          "set_track",
          [](Assembler& self, std::shared_ptr<railhopf::TrackInput> track) {
            self.set_track(std::shared_ptr<const railhopf::TrackInput>(std::move(track)));
          },
          py::arg("track").none(true), "Drive the vehicle by a track input (None: the ideal track).")
      .def_property_readonly("wheelset_positions", &Assembler::wheelset_positions,
                             "Longitudinal positions of the wheelsets [m], forward positive.")
      .def_property_readonly("has_track", [](const Assembler& self) { return static_cast<bool>(self.track()); });
}
