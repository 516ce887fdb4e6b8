// Bindings of the creep laws (railhopf/creep/laws.hpp): one patch's forces under every law.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <chrono>
#include <memory>

#include "railhopf/creep/laws.hpp"
#include "railhopf/wheelset.hpp"

namespace py = pybind11;
using namespace railhopf::creep;

namespace {

using Rows = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A wheel's patches from rows of the kWheelColumns quantities (r, delta, contact, normal, a, b,
// c11, c22, c23, c33), one row per patch.
int fill_patches(const Rows& rows, const char* side, std::array<railhopf::contact::WheelContact, railhopf::contact::kMaxPatches>& out) {
  using railhopf::contact::kMaxPatches;
  using railhopf::contact::kWheelColumns;
  if (rows.ndim() != 2 || rows.shape(1) != static_cast<py::ssize_t>(kWheelColumns) || rows.shape(0) < 1 ||
      rows.shape(0) > kMaxPatches)
    throw py::value_error(std::string("the ") + side + " wheel needs 1 to " + std::to_string(kMaxPatches) +
                          " patches of " + std::to_string(kWheelColumns) + " quantities each");
  for (py::ssize_t k = 0; k < rows.shape(0); ++k) {
    railhopf::contact::unpack(rows.data(k, 0), out[k]);
    for (py::ssize_t q = 0; q < rows.shape(1); ++q)
      if (!std::isfinite(*rows.data(k, q)))
        throw py::value_error(std::string("the ") + side + " wheel's patch " + std::to_string(k + 1) +
                              " has a quantity that is not a number");
  }
  return static_cast<int>(rows.shape(0));
}

py::dict wheel_dict(const railhopf::WheelForces& w) {
  py::dict d;
  d["Fx_N"] = w.Fx, d["Fy_N"] = w.Fy, d["Mz_Nm"] = w.Mz, d["Ny_N"] = w.Ny, d["Nz_N"] = w.Nz, d["Fz_N"] = w.Fz;
  d["Y_N"] = w.Y(), d["Q_N"] = w.Q(), d["wear_N"] = w.wear;
  py::list patches;
  for (int k = 0; k < w.patches; ++k) {
    const railhopf::PatchForces& p = w.patch[k];
    py::dict q;
    q["Fx_N"] = p.Fx, q["Fs_N"] = p.Fy, q["Mz_Nm"] = p.Mz, q["xi_x"] = p.xi_x, q["xi_y"] = p.xi_y;
    q["xi_sp_1_m"] = p.xi_sp, q["N_N"] = p.N, q["angle_rad"] = p.angle, q["position_m"] = p.position;
    q["radius_m"] = p.radius;
    patches.append(q);
  }
  d["patches"] = patches;
  return d;
}

}  // namespace

void register_creep(py::module_& m) {
  py::class_<Patch>(m, "CreepPatch",
                    "One contact patch: semi-axes a (rolling direction), b [m], normal load [N], friction "
                    "coefficient, shear modulus G [Pa] and Kalker's coefficients C11, C22, C23, C33 [-].")
      .def(py::init([](double a, double b, double normal_force, double mu, double G, double c11, double c22,
                       double c23, double c33) { return Patch{a, b, normal_force, mu, G, c11, c22, c23, c33}; }),
           py::arg("a"), py::arg("b"), py::arg("normal_force"), py::arg("mu"), py::arg("G"), py::arg("c11"),
           py::arg("c22"), py::arg("c23"), py::arg("c33") = 0.0)
      .def_readonly("a", &Patch::a)
      .def_readonly("b", &Patch::b)
      .def_readonly("normal_force", &Patch::N)
      .def_readonly("mu", &Patch::mu)
      .def_readonly("G", &Patch::G)
      .def_readonly("c11", &Patch::c11)
      .def_readonly("c22", &Patch::c22)
      .def_readonly("c23", &Patch::c23)
      .def_readonly("c33", &Patch::c33);
  py::class_<PolachFriction>(m, "PolachFriction",
                             "Polach (2005)'s adhesion parameters: kA, kS [-] (reduction of the Kalker slope in "
                             "the adhesion and slip areas), A [-] (mu at infinite slip speed over mu0), B [s/m] "
                             "(rate of the fall). Defaults: Polach (1999), no reduction, constant friction.")
      .def(py::init([](double kA, double kS, double A, double B) {
             if (!(kA > 0.0 && kA <= 1.0)) throw py::value_error("Polach kA = " + railhopf::number_text(kA) + " must be in (0, 1]");
             if (!(kS > 0.0 && kS <= kA)) throw py::value_error("Polach kS = " + railhopf::number_text(kS) + " must be in (0, kA]");
             if (!(A > 0.0 && A <= 1.0)) throw py::value_error("Polach A = " + railhopf::number_text(A) + " must be in (0, 1]");
             if (!(B >= 0.0) || !std::isfinite(B)) throw py::value_error("Polach B = " + railhopf::number_text(B) + " s/m must be >= 0");
             return PolachFriction{kA, kS, A, B};
           }),
           py::arg("kA") = 1.0, py::arg("kS") = 1.0, py::arg("A") = 1.0, py::arg("B") = 0.0)
      .def_readonly("kA", &PolachFriction::kA)
      .def_readonly("kS", &PolachFriction::kS)
      .def_readonly("A", &PolachFriction::A)
      .def_readonly("B", &PolachFriction::B);
  m.attr("creep_laws") = py::make_tuple("linear", "she", "fastsim", "polach");
  m.def(
      "creep_forces",
      [](const std::string& law, const Patch& patch, py::array_t<double, py::array::c_style | py::array::forcecast> xi_x,
         py::array_t<double, py::array::c_style | py::array::forcecast> xi_y,
         py::array_t<double, py::array::c_style | py::array::forcecast> xi_sp, std::optional<std::pair<int, int>> grid,
         double speed, const PolachFriction& friction) {
        Law l;
        try {
          l = law_named(law);
        } catch (const std::invalid_argument& e) {
          throw py::value_error(e.what());
        }
        const py::ssize_t n = xi_x.size();
        if (xi_y.size() != n || xi_sp.size() != n) throw py::value_error("xi_x, xi_y and xi_sp need the same length");
        if (grid && (grid->first < 1 || grid->second < 1))
          throw py::value_error("the FASTSIM grid needs at least one element each way, got " +
                                std::to_string(grid->first) + " x " + std::to_string(grid->second));
        LawOptions o;
        o.fastsim_grid = grid.has_value();
        if (grid) o.grid = FastsimGrid{grid->first, grid->second};
        o.friction = friction;
        o.speed = speed;
        const double *x = xi_x.data(), *y = xi_y.data(), *s = xi_sp.data();
        for (py::ssize_t k = 0; k < n; ++k) {
          try {
            check_input(patch, x[k], y[k], s[k]);
          } catch (const std::invalid_argument& e) {
            throw py::value_error(e.what());
          }
        }
        if (!(speed >= 0.0) || !std::isfinite(speed))
          throw py::value_error("speed = " + railhopf::number_text(speed) + " m/s must be >= 0");
        py::array_t<double> out({n, static_cast<py::ssize_t>(3)});
        double* o_ = out.mutable_data();
        {
          py::gil_scoped_release release;
          for (py::ssize_t k = 0; k < n; ++k) {
            const Forces f = forces(l, patch, x[k], y[k], s[k], o);
            o_[3 * k] = f.Fx, o_[3 * k + 1] = f.Fy, o_[3 * k + 2] = f.Mz;
          }
        }
        return out;
      },
      py::arg("law"), py::arg("patch"), py::arg("xi_x"), py::arg("xi_y"), py::arg("xi_sp"), py::kw_only(),
      py::arg("grid") = py::none(), py::arg("speed") = 0.0, py::arg("friction") = PolachFriction{},
      "Creep forces Fx, Fy [N] and spin moment Mz [N m] of a patch under a law ('linear', 'she', 'fastsim', "
      "'polach') at creepages xi_x, xi_y [-] and xi_sp [1/m] (arrays of one length): an (n, 3) array. FASTSIM "
      "from its table, or on grid = (nx, ny); speed [m/s] for Polach's falling friction. Forces oppose the "
      "creepages (railhopf/creep.hpp).");
  m.def(
      "wheelset_patch_forces",
      [](const Rows& left, const Rows& right, double roll, double r0, double speed, double yaw, double yaw_rate,
         double lateral_velocity, double spin, bool free_rotation, double G, double mu, const std::string& law) {
        Law l;
        try {
          l = law_named(law);
        } catch (const std::invalid_argument& e) {
          throw py::value_error(e.what());
        }
        const auto positive = [](const char* what, double v, const char* unit) {
          if (!(v > 0.0) || !std::isfinite(v))
            throw py::value_error(std::string(what) + " = " + railhopf::number_text(v) + unit + " must be positive");
        };
        positive("speed", speed, " m/s");
        positive("r0", r0, " m");
        positive("shear modulus G", G, " Pa");
        positive("friction coefficient mu", mu, "");
        for (auto [what, v] : {std::pair{"yaw", yaw}, {"yaw rate", yaw_rate}, {"lateral velocity", lateral_velocity},
                               {"spin", spin}, {"roll", roll}})
          if (!std::isfinite(v)) throw py::value_error(std::string(what) + " = " + railhopf::number_text(v) + " is not a number");
        railhopf::contact::ContactState c;
        c.roll = roll;
        c.left_patches = fill_patches(left, "left", c.left_patch);
        c.right_patches = fill_patches(right, "right", c.right_patch);
        c.left = c.left_patch[0], c.right = c.right_patch[0];
        if (l != Law::linear && l != Law::she) {
          // every law but the linear ones needs a loaded ellipse: refuse a zero semi-axis by name
          for (int side = 0; side < 2; ++side)
            for (int k = 0; k < (side == 0 ? c.left_patches : c.right_patches); ++k) {
              const auto& w = side == 0 ? c.left_patch[k] : c.right_patch[k];
              try {
                check_input(railhopf::patch(w, G, mu), 0.0, 0.0, 0.0);
              } catch (const std::invalid_argument& e) {
                throw py::value_error(std::string(side == 0 ? "left" : "right") + " wheel, patch " +
                                      std::to_string(k + 1) + ": " + e.what());
              }
            }
        }
        const railhopf::contact::FixedContact source(c, 1e-3);
        railhopf::WheelsetForces w;
        {
          py::gil_scoped_release release;
          w = railhopf::wheelset_forces(source, r0, speed, 0.0, lateral_velocity, yaw, yaw_rate, G, mu, l,
                                        free_rotation ? railhopf::Spin::quasi_static : railhopf::Spin::dynamic, spin);
        }
        py::dict d;
        d["Fy_N"] = w.Fy, d["Mz_Nm"] = w.Mz, d["spin_rad_s"] = w.spin, d["spin_torque_Nm"] = w.spin_torque;
        d["left"] = wheel_dict(w.left), d["right"] = wheel_dict(w.right);
        return d;
      },
      py::arg("left"), py::arg("right"), py::kw_only(), py::arg("roll"), py::arg("r0"), py::arg("speed"),
      py::arg("yaw") = 0.0, py::arg("yaw_rate") = 0.0, py::arg("lateral_velocity") = 0.0, py::arg("spin") = 0.0,
      py::arg("free_rotation") = false, py::arg("G"), py::arg("mu"), py::arg("law"),
      "Wheel-rail forces of a wheelset whose wheels touch on the given patches (railhopf/wheelset.hpp, each patch's "
      "creepages and forces, summed per wheel): left, right are (patches, 10) arrays of r, delta, contact, normal, "
      "a, b, c11, c22, c23, c33 [SI] (one to three rows). roll [rad] (constant: no roll rate), r0 [m] the centred "
      "radius, speed [m/s], yaw [rad], yaw_rate [rad/s], lateral_velocity [m/s], spin [rad/s] the rotation speed's "
      "deviation from speed / r0 (or free_rotation: the quasi-static speed at which the longitudinal forces exert "
      "no moment). A dict of the sums and, per wheel, each patch's forces in its contact plane.");
  m.def(
      "wheelset_forces_cost",
      [](std::shared_ptr<railhopf::contact::ContactSource> source, const std::string& law, long n, double y_max,
         double speed) {
        Law l;
        try {
          l = law_named(law);
        } catch (const std::invalid_argument& e) {
          throw py::value_error(e.what());
        }
        if (!source) throw py::value_error("needs a contact source");
        if (n < 1) throw py::value_error("n = " + std::to_string(n) + " evaluations must be at least 1");
        py::gil_scoped_release release;
        const double r0 = railhopf::centred_radius(*source);
        if (l == Law::fastsim) FastsimTable::instance();  // built before the clock starts
        double sink = 0.0;
        const auto start = std::chrono::steady_clock::now();
        for (long k = 0; k < n; ++k) {
          const double u = static_cast<double>(k % 1000) / 999.0 * 2.0 - 1.0;
          const railhopf::WheelsetForces w = railhopf::wheelset_forces(*source, r0, speed, y_max * u, 0.01 * u,
                                                                       2e-3 * u, 0.02 * u, 8.2677e10, 0.15, l);
          sink += w.Fy;
        }
        const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() / n;
        return std::isfinite(sink) ? ns : ns;
      },
      py::arg("source"), py::arg("law"), py::arg("n"), py::arg("y_max"), py::arg("speed"),
      "Mean cost [ns] of one wheel-rail force evaluation of a wheelset (railhopf/wheelset.hpp) under a creep law, "
      "over n states with lateral displacements across [-y_max, y_max] [m], yaw to 2 mrad, at speed [m/s] "
      "(benchmarks/bench_creep.py).");
}
