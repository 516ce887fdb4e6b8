// The generic multibody vehicle: rigid bodies and wheelsets as arrays, force elements between
// points on them (vehicle/elements.hpp), evaluated in one loop; the wheel-rail forces of every
// wheelset from its contact source (railhopf/wheelset.hpp). Built from a vehicle description
// (docs/vehicles.md, src/railhopf/models/vehicle.py).
//
// Kinematics (docs/vehicles.md, "Kinematics"): each body has the six coordinates x, y, z, roll,
// pitch, yaw of its centre of gravity relative to its rest position in the track frame (x forward,
// y to the left, z up; rotations right-handed about those axes), small angles as in the published
// models: a point at r from the centre of gravity moves by u = t + theta x r. The coordinates are
// measured from the static equilibrium on the ideal track, where gravity and the static preloads of
// the elements cancel; they therefore do not appear in the equations of motion (the small-angle
// model has no geometric stiffness). The held coordinates stay zero, except a wheelset's roll,
// which follows its contact geometry (the source's roll angle, as in cooperrider and car17).
// A wheelset whose z and roll are free carries its load on its wheels instead
// (railhopf/vehicle/wheel_load.hpp): each wheel's normal force from its penetration, gravity and the
// static preloads as the constant static wheel loads; optionally each rail on a moving track
// (railhopf/moving_track.hpp, its vertical column, states measured from its loaded rest).
//
// Links with one degree of freedom (axle-box rotary arms; docs/vehicles.md, "Links"): a body whose
// motion is its parent's motion at the pivot plus a rotation beta about one track axis a through the
// pivot p. With c_P, c_L the rest positions of the parent's and the link's centres of gravity:
//   theta_L = theta_P + beta a,   t_L = t_P + theta_P x (c_L - c_P) + beta a x (c_L - p),
// i.e. the link's six motions are q_L = J q_P + g beta (q = x y z roll pitch yaw). Its coordinate is
// beta; by virtual work its generalised force is g . Q_L = a . (M_L + (c_L - p) x F_L) (the moment
// about the pivot axis) and the parent receives J^T Q_L (the link's force and moment moved to the
// parent's centre of gravity). The mass matrix is sum_b B_b^T M_b B_b over the bodies' maps B_b from
// the coordinates to their six motions: symmetric and constant (small angles), inverted once.
//
// States: the free coordinates (body by body, in the order x y z roll pitch yaw), their rates, the
// internal states of the series elements (elongation of the damper [m]; unused, relaxing to zero, when
// the series stiffness is 0: the damper rigidly attached), then one spin state per
// wheelset (deviation of its rotation speed from V / r0 [rad/s]; a state with spin = 2), then, on the
// moving track, per wheelset with free z and roll the rail and sleeper of its left and right rail
// (u_r du_r u_s du_s each [m, m/s]).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "railhopf/contact/source.hpp"
#include "railhopf/model.hpp"
#include "railhopf/moving_track.hpp"
#include "railhopf/track.hpp"
#include "railhopf/vehicle/elements.hpp"
#include "railhopf/vehicle/wheel_load.hpp"
#include "railhopf/wheelset.hpp"

namespace railhopf::vehicle {

struct Body {
  std::string name;
  double mass = 0;                                 // [kg]
  std::array<double, 9> inertia{};                 // about the centre of gravity, track axes, row-major [kg m^2]
  Vec3 cg{0, 0, 0};                                // rest position of the centre of gravity [m]
  std::array<bool, 6> free{};                      // x y z roll pitch yaw
  int wheelset = -1;                               // index into the wheelsets, -1: not a wheelset
  int parent = -1;                                 // a link: the index of the body it pivots on, -1: not a link
  Vec3 pivot{0, 0, 0};                             // a link: rest position of its pivot [m]
  int axis = 1;                                    // a link: its rotation axis (0 x, 1 y, 2 z); free[3 + axis]
};

struct Wheelset {
  int body = -1;        // its body
  int source = 0;       // index of its contact source (wheel-rail forces of railhopf/wheelset.hpp)
  bool linear = false;  // instead: the linear wheelset on a cone (linear_wheelset_forces)
  LinearWheelset law;   // its data
  WheelLoadLaw load;    // z and roll free: its wheels' normal contact (static loads from the description)
};

struct WheelRail {
  double G = 8.0e10, mu = 0.3;  // shear modulus [Pa], adhesion coefficient [1]
  creep::Law creep = creep::Law::she;  // the creep law (railhopf/creep/laws.hpp)
  double spin = 0;              // 0, 1 or 2 (railhopf::Spin)
  bool gyroscopic = true;       // the wheelset's gyroscopic yaw moment -Iyy (V/r0) d(roll)/dt
  bool moving_track = false;    // wheelsets with free z and roll: each rail on the moving track's column
  TrackColumn track;            // its vertical column (per wheel)
};

// A derived acceleration output: the component `axis` (0 x, 1 y, 2 z) of the acceleration of the
// point r (relative to the centre of gravity) of body `body` [m/s^2], named with its unit.
struct AccelerationOutput {
  std::string name;
  int body = 0;
  Vec3 r{0, 0, 0};
  int axis = 1;
};

// The most bodies a description may hold (the evaluation works on arrays on the stack).
inline constexpr int kMaxBodies = 48;

class Assembler : public Model, public TrackDriven {
 public:
  Assembler(std::vector<Body> bodies, std::vector<Wheelset> wheelsets, std::vector<Element> elements, WheelRail wr,
            std::vector<std::shared_ptr<const contact::ContactSource>> sources,
            std::vector<AccelerationOutput> accelerations = {})
      : bodies_(std::move(bodies)), wheelsets_(std::move(wheelsets)), elements_(std::move(elements)), wr_(wr),
        sources_(std::move(sources)), accelerations_(std::move(accelerations)) {
    for (const AccelerationOutput& a : accelerations_)
      if (a.body < 0 || a.body >= static_cast<int>(bodies_.size()) || a.axis < 0 || a.axis > 2)
        throw std::invalid_argument("output " + a.name + ": no body or axis");
    if (static_cast<int>(bodies_.size()) > kMaxBodies)
      throw std::invalid_argument("at most " + std::to_string(kMaxBodies) + " bodies");
    spin_ = spin_mode(wr_.spin);
    for (int ib = 0; ib < static_cast<int>(bodies_.size()); ++ib) {
      const Body& b = bodies_[ib];
      if (!(b.mass > 0.0)) throw std::invalid_argument("body " + b.name + ": mass must be positive");
      if (b.parent >= 0) check_link(ib);
      for (int d = 0; d < 6; ++d) coord_.push_back(b.free[d] ? n_coords_++ : -1);
      rotation_inverse_.push_back(free_inverse(b));
    }
    if (!links_.empty()) invert_mass();
    for (Element& e : elements_) {
      e.check();
      for (int b : {e.body_a, e.body_b})
        if (b < -1 || b >= static_cast<int>(bodies_.size())) throw std::invalid_argument("element " + e.name + ": no body");
      if (e.kind == ElementKind::series) e.state = n_internal_++;
    }
    for (const Wheelset& w : wheelsets_) {
      const Body& b = bodies_.at(w.body);
      if (w.linear) {
        if (!(w.law.a > 0.0 && w.law.r0 > 0.0))
          throw std::invalid_argument("wheelset " + b.name + ": the linear law needs a > 0 and r0 > 0");
        if (b.free[2] || b.free[3]) throw std::invalid_argument("wheelset " + b.name + ": hold z and roll");
        r0_.push_back(w.law.r0);
        continue;
      }
      if (w.source < 0 || w.source >= static_cast<int>(sources_.size()) || !sources_[w.source])
        throw std::invalid_argument("a wheelset has no contact source");
      if (spin_ == Spin::dynamic && !(b.inertia[4] > 0.0))
        throw std::invalid_argument("spin = 2 (dynamic) needs a positive spin inertia Iyy of wheelset " + b.name);
      r0_.push_back(centred_radius(*sources_[w.source]));
    }
    loaded_.resize(wheelsets_.size());
    for (size_t n = 0; n < wheelsets_.size(); ++n) {
      const Body& b = bodies_[wheelsets_[n].body];
      if (!wheelsets_[n].linear && (b.free[2] || b.free[3])) setup_loaded(n);
    }
  }

  // Mass of one bogie (its frame, links and wheelsets) [kg], for EN 14363's frame instability limit; NaN: none.
  double bogie_mass = std::numeric_limits<double>::quiet_NaN();

  // Penetrations d0 [m] of the left and right wheel of wheelset n at its static load (0: z and roll held).
  std::array<double, 2> static_approaches(int n) const {
    const Loaded& L = loaded_.at(n);
    return {L.d0[0], L.d0[1]};
  }
  bool carries_load(int n) const { return loaded_.at(n).on; }

  int n_states() const override {
    return 2 * n_coords_ + n_internal_ + static_cast<int>(wheelsets_.size()) + n_track_;
  }
  int n_coordinates() const { return n_coords_; }
  int n_internal() const { return n_internal_; }
  // Index of body b's coordinate d (0-5: x y z roll pitch yaw) in the state vector, -1 if held.
  int coordinate(int b, int d) const { return coord_.at(6 * b + d); }
  const std::vector<Body>& bodies() const { return bodies_; }
  const std::vector<Element>& elements() const { return elements_; }
  const std::vector<Wheelset>& wheelsets() const { return wheelsets_; }

  // The mass matrix [kg, kg m, kg m^2] in the coordinates of element_forces (6 per body; a link's
  // only coordinate is its rotation, slot 3 + axis, its other rows and columns zero), row-major.
  std::vector<double> mass_matrix() const {
    const int n = 6 * static_cast<int>(bodies_.size());
    std::vector<double> M(static_cast<size_t>(n) * n, 0.0), u(n), w(n);
    for (int i = 0; i < n; ++i) {
      std::fill(u.begin(), u.end(), 0.0);
      u[i] = 1.0;
      place_links(u.data());
      for (int j = 0; j <= i; ++j) {
        std::fill(w.begin(), w.end(), 0.0);
        w[j] = 1.0;
        place_links(w.data());
        double m = 0.0;  // sum_b (B_b e_i)^T M_b (B_b e_j)
        for (size_t b = 0; b < bodies_.size(); ++b) {
          const double* p = u.data() + 6 * b;
          const double* q = w.data() + 6 * b;
          const Body& body = bodies_[b];
          m += body.mass * (p[0] * q[0] + p[1] * q[1] + p[2] * q[2]);
          for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) m += p[3 + r] * body.inertia[3 * r + c] * q[3 + c];
        }
        M[static_cast<size_t>(i) * n + j] = M[static_cast<size_t>(j) * n + i] = m;
      }
    }
    return M;
  }

  // Generalised gravity forces [N, N m] in the coordinates of element_forces (gravity g [m/s^2] down).
  std::vector<double> gravity_forces(double g) const {
    std::vector<double> Q(6 * bodies_.size(), 0.0);
    for (size_t b = 0; b < bodies_.size(); ++b) Q[6 * b + 2] = -bodies_[b].mass * g;
    reduce_links(Q.data());
    return Q;
  }
  double centred_rolling_radius() const { return r0_.empty() ? 0.0 : r0_[0]; }

  std::vector<double> wheelset_positions() const override {
    std::vector<double> x;
    for (const Wheelset& w : wheelsets_) x.push_back(bodies_[w.body].cg[0]);
    return x;
  }

  void rhs(double t, const double* x, double V, double* dx) const override { evaluate(t, x, V, dx, nullptr); }

  // The zero state (the coordinates are measured from the static equilibrium on the ideal track). With a
  // track, each wheelset that carries its load starts where its rails are at t = 0: centred on their
  // alignment, at their level and cross level (and the rates), raised and rolled by the contact
  // geometry there (the kinematic surface of loaded_forces), its moving track resting on the
  // foundation there; and the suspended bodies where their elements' forces balance on those
  // wheelsets (linear stiffness), so that a run starts at the static penetrations and wheel loads.
  void equilibrium(double V, double* x) const override {
    for (int i = 0; i < n_states(); ++i) x[i] = 0.0;
    if (!track_) return;
    place_wheelsets_on_rails(V, x);
    // The suspended bodies' free coordinates c: element forces f(u_w + u_c) = 0, K u_c = f(u_w).
    std::vector<int> cols;
    for (int i = 0; i < 6 * static_cast<int>(bodies_.size()); ++i)
      if (coord_[i] >= 0 && bodies_[i / 6].wheelset < 0) cols.push_back(i);
    if (cols.empty()) return;
    const size_t n = 6 * bodies_.size();
    std::vector<double> u(n, 0.0), zero(n, 0.0);
    for (size_t i = 0; i < n; ++i)
      if (coord_[i] >= 0 && bodies_[i / 6].wheelset >= 0) u[i] = x[coord_[i]];
    const std::vector<double> f = element_forces(u, zero);
    const int m = static_cast<int>(cols.size());
    Eigen::MatrixXd K(m, m);
    Eigen::VectorXd rhs(m);
    const double h = 1e-6;
    for (int j = 0; j < m; ++j) {
      std::vector<double> up(n, 0.0), um(n, 0.0);
      up[cols[j]] = h, um[cols[j]] = -h;
      const std::vector<double> fp = element_forces(up, zero), fm = element_forces(um, zero);
      for (int i = 0; i < m; ++i) K(i, j) = -(fp[cols[i]] - fm[cols[i]]) / (2 * h);
    }
    for (int i = 0; i < m; ++i) rhs(i) = f[cols[i]];
    const Eigen::VectorXd uc = K.completeOrthogonalDecomposition().solve(rhs);
    for (int i = 0; i < m; ++i) x[coord_[cols[i]]] = uc(i);
  }

 private:
  // The loaded wheelsets of the start state on a track (equilibrium): y, z, roll and their rates from the
  // rails at t = 0 and the kinematic surface there, and their moving track's rails and sleepers.
  void place_wheelsets_on_rails(double V, double* x) const {
    for (size_t n = 0; n < wheelsets_.size(); ++n) {
      const Loaded& L = loaded_[n];
      if (!L.on) continue;
      const int b = wheelsets_[n].body, y = coord_[6 * b + 1], z = coord_[6 * b + 2], roll = coord_[6 * b + 3];
      const RailInput r = rail_input(0.0, V, bodies_[b].cg[0], static_cast<int>(n) + 1);
      double z0 = 0.0, phi0 = 0.0;
      for (const double yw : {-0.5 * r.g, 0.5 * r.g}) {  // the wheels' lateral positions on their rails
        double zs, dzs, phis, dphis;
        L.surface.eval(yw, zs, dzs, phis, dphis);
        if (L.surface.has_roll()) phis = sources_[wheelsets_[n].source]->at(yw).roll;
        z0 += 0.5 * zs, phi0 += 0.5 * phis;
      }
      if (y >= 0) x[y] = r.a, x[n_coords_ + y] = r.va;
      x[z] = r.z + z0, x[n_coords_ + z] = r.vz;
      x[roll] = std::sin(r.c) + phi0, x[n_coords_ + roll] = std::cos(r.c) * r.vc;
      for (int side = 0; side < 2 && L.track >= 0; ++side) {  // the rail and sleeper on the foundation
        const double s = side == 0 ? 1.0 : -1.0;
        const double f = r.z + s * L.half * std::sin(r.c), vf = r.vz + s * L.half * std::cos(r.c) * r.vc;
        double* col = x + L.track + 4 * side;
        col[0] = col[2] = f, col[1] = col[3] = vf;
      }
    }
  }

 public:

  // Per wheelset n and wheel L/R: guiding force Y, wheel load Q (the contact source's) and wear number T gamma [N];
  // then the acceleration outputs.
  std::vector<std::string> output_names() const override {
    std::vector<std::string> o;
    for (size_t n = 1; n <= wheelsets_.size(); ++n)
      for (const char* side : {"L", "R"})
        for (const char* q : {"Y", "Q", "Tg"}) o.push_back(std::string(q) + std::to_string(n) + side + "_N");
    for (const AccelerationOutput& a : accelerations_) o.push_back(a.name);
    for (size_t n = 0; n < wheelsets_.size(); ++n)  // the penetrations of the wheels that carry their load [m]
      if (loaded_[n].on)
        for (const char* side : {"L", "R"}) o.push_back("d" + std::to_string(n + 1) + side + "_m");
    return o;
  }
  void outputs(double t, const double* x, double V, double* out) const override {
    std::vector<double> dx(n_states());
    std::vector<WheelsetForces> w(wheelsets_.size());
    std::vector<std::array<double, 2>> pen(wheelsets_.size());
    evaluate(t, x, V, dx.data(), w.data(), pen.data());
    for (size_t n = 0; n < w.size(); ++n) {
      const WheelForces* wf[2] = {&w[n].left, &w[n].right};
      for (int side = 0; side < 2; ++side) {
        out[6 * n + 3 * side] = wf[side]->Y();
        out[6 * n + 3 * side + 1] = wf[side]->Q();
        out[6 * n + 3 * side + 2] = wf[side]->wear;
      }
    }
    double* acc = out + 6 * w.size();
    for (const AccelerationOutput& a : accelerations_) {
      double q[6];
      for (int d = 0; d < 6; ++d) {
        const int c = coord_[6 * a.body + d];
        q[d] = c >= 0 ? dx[n_coords_ + c] : 0.0;
      }
      *acc++ = point(q, a.r)[a.axis];
    }
    for (size_t n = 0; n < w.size(); ++n)
      if (loaded_[n].on) *acc++ = pen[n][0], *acc++ = pen[n][1];
  }

  // Generalised forces [N, N m] of the elements on every body's six coordinates at positions and
  // rates pos, vel (6 per body; a link's rotation relative to its parent in slot 3 + axis, its other
  // slots unused) with the internal states e; the series elements act as their dampers alone (the
  // rest state of a spring in series with a damper: no static stiffness). For the static equilibrium
  // and the rest modes (railhopf vehicle check).
  std::vector<double> element_forces(std::vector<double> pos, std::vector<double> vel) const {
    const size_t n = 6 * bodies_.size();
    if (pos.size() != n || vel.size() != n) throw std::invalid_argument("needs 6 positions and rates per body");
    std::vector<double> Q(n, 0.0);
    place_links(pos.data());
    place_links(vel.data());
    accumulate(pos.data(), vel.data(), nullptr, Q.data(), nullptr);
    reduce_links(Q.data());
    return Q;
  }

 private:
  // A wheelset that carries its load (wheel_load.hpp): its kinematic surface, per wheel (left, right)
  // the static normal force N0 [N], penetration d0 [m] and compliance D [m/N^(2/3)] of a given
  // static approach (0: Hertz's from the table at each y); the constant generalised forces of gravity
  // and the preloads on its z [N] and roll [N m]; its first moving-track state (-1: rigid track).
  struct Loaded {
    bool on = false;
    KinematicSurface surface;
    double N0[2] = {0, 0}, d0[2] = {0, 0}, D[2] = {0, 0};
    double Fz = 0, Mx = 0, half = 0;
    int track = -1;
  };

  void setup_loaded(size_t n) {
    const Wheelset& ws = wheelsets_[n];
    const Body& b = bodies_[ws.body];
    const WheelLoadLaw& law = ws.load;
    if (!(b.free[2] && b.free[3])) throw std::invalid_argument("wheelset " + b.name + ": free z and roll together");
    if (!(b.inertia[0] > 0.0)) throw std::invalid_argument("wheelset " + b.name + ": free roll needs Ixx > 0");
    if (!(law.E > 0.0) || !(law.nu >= 0.0 && law.nu < 0.5) || !(law.load_limit > 1.0) || !(law.static_approach >= 0.0))
      throw std::invalid_argument("wheelset " + b.name + ": normal contact needs E > 0, 0 <= nu < 0.5, load_limit > 1 "
                                  "and static_approach >= 0, got E = " + number_text(law.E) + " Pa, nu = " +
                                  number_text(law.nu) + ", load_limit = " + number_text(law.load_limit) +
                                  ", static_approach = " + number_text(law.static_approach) + " m");
    Loaded& L = loaded_[n];
    const contact::ContactSource& src = *sources_[ws.source];
    L.surface = KinematicSurface(src);
    if (!(law.static_approach > 0.0)) L.surface.tabulate_compliance(src, law.E, law.nu);
    const contact::ContactState c = src.at(0.0);
    const contact::WheelContact* wc[2] = {&c.left, &c.right};
    for (const contact::WheelContact* w : wc)
      if (!(w->a > 0.0 && w->b > 0.0))
        throw std::invalid_argument("wheelset " + b.name + ": the contact table has no patch at y = 0");
    for (int side = 0; side < 2; ++side) {
      const double Q0 = law.static_load[side];
      if (!(Q0 > 0.0))
        throw std::invalid_argument("wheelset " + b.name + ": static wheel load " + number_text(Q0) + " N must be positive");
      L.N0[side] = Q0 / std::cos(wc[side]->angle);
      if (law.static_approach > 0.0) {
        L.d0[side] = law.static_approach;
        L.D[side] = law.static_approach / std::pow(L.N0[side], 2.0 / 3.0);
      } else {
        L.d0[side] = L.surface.compliance(side, 0.0) * std::pow(L.N0[side], 2.0 / 3.0);
      }
      const double s = side == 0 ? 1.0 : -1.0;
      const double Ny = -s * L.N0[side] * std::sin(wc[side]->angle);
      L.Fz += Q0;
      L.Mx += wc[side]->position * Q0 + wc[side]->radius * Ny;
    }
    L.half = 0.5 * (c.left.position - c.right.position);
    if (wr_.moving_track) {
      wr_.track.check("vertical");
      L.track = 2 * n_coords_ + n_internal_ + static_cast<int>(wheelsets_.size()) + n_track_;
      n_track_ += 8;
    }
    L.on = true;
  }

  // The wheel-rail forces of the loaded wheelset n (header) under the track input r: into its
  // generalised forces q (6), its moving track's rates into dx; c the wheelset forces, pen (optional) the penetrations [m].
  void loaded_forces(size_t n, double V, const double* x, const RailInput& r, const double* p,
                     const double* w, double* q, double spin, double* dx, WheelsetForces& c, double* pen) const {
    const Wheelset& ws = wheelsets_[n];
    const Body& b = bodies_[ws.body];
    const Loaded& L = loaded_[n];
    const contact::ContactSource& src = *sources_[ws.source];
    // The rails' heights and rates [m, m/s]: the level and cross level, or the moving track's rails.
    double h[2], vh[2], f[2], vf[2];
    const double sc = std::sin(r.c), vsc = std::cos(r.c) * r.vc;
    for (int side = 0; side < 2; ++side) {
      const double s = side == 0 ? 1.0 : -1.0;
      f[side] = r.z + s * L.half * sc, vf[side] = r.vz + s * L.half * vsc;
      h[side] = L.track >= 0 ? x[L.track + 4 * side] : f[side];
      vh[side] = L.track >= 0 ? x[L.track + 4 * side + 1] : vf[side];
    }
    RailInput rail = r;
    rail.c = (h[0] - h[1]) / (2.0 * L.half), rail.vc = (vh[0] - vh[1]) / (2.0 * L.half);
    const double z_rail = 0.5 * (h[0] + h[1]);
    const double yw[2] = {p[1] - r.a - 0.5 * r.g, p[1] - r.a + 0.5 * r.g};
    WheelLoads loads;
    loads.roll_rate = w[3] - rail.vc;
    contact::WheelContact wheel[2];
    try {
      for (int side = 0; side < 2; ++side) {
        const double s = side == 0 ? 1.0 : -1.0;
        const contact::ContactState cs = src.at(yw[side]);
        const contact::WheelContact& wc = wheel[side] = side == 0 ? cs.left : cs.right;
        double z0, dz0, phi0, dphi0;
        L.surface.eval(yw[side], z0, dz0, phi0, dphi0);
        if (L.surface.has_roll()) phi0 = cs.roll;  // the source's own roll
        const double dz = p[2] - z_rail - z0, dphi = p[3] - rail.c - phi0;
        const double st = std::sin(wc.angle), ct = std::cos(wc.angle);
        const double d = L.d0[side] + s * st * wc.radius * dphi - ct * (dz + wc.position * dphi);
        if (pen) pen[side] = d;
        double N = 0.0;
        if (d > 0.0) {
          const double D = L.D[side] > 0.0 ? L.D[side] : L.surface.compliance(side, yw[side]);
          N = std::pow(d / D, 1.5);
        }
        if (!(N <= ws.load.load_limit * L.N0[side]))
          throw ModelDomainError(std::string(side == 0 ? "left" : "right") + " wheel: penetration " +
                                 number_text(d * 1e3) + " mm (" + number_text(N / L.N0[side]) +
                                 " static loads) is beyond the normal-contact law's range (up to " +
                                 number_text(ws.load.load_limit) + " times the static wheel load " +
                                 number_text(L.N0[side] * 1e-3) + " kN)");
        loads.N[side] = N;
      }
      c = wheelset_forces(src, r0_[n], V, p[1], w[1], p[5], w[5], wr_.G, wr_.mu, wr_.creep, spin_, spin, &rail, &loads);
    } catch (const ModelDomainError& e) {
      throw ModelDomainError("wheelset " + b.name + ": " + e.what());
    }
    // Forces at the contact points (p_s, -r_s) from the axle centre; less gravity and the preloads.
    const WheelForces* wf[2] = {&c.left, &c.right};
    double Fz = 0.0, Mx = 0.0;
    for (int side = 0; side < 2; ++side) {
      Fz += wf[side]->Q();
      Mx += wheel[side].position * wf[side]->Q() + wheel[side].radius * wf[side]->Y();
    }
    q[1] += c.Fy;
    q[2] += Fz - L.Fz;
    q[3] += Mx - L.Mx;
    q[5] += c.Mz;
    if (wr_.gyroscopic) {
      const double H = b.inertia[4] * (V / r0_[n] + c.spin);  // the wheelset's spin momentum [N m s]
      q[5] -= H * w[3];
      q[3] += H * w[5];
    }
    if (L.track >= 0)
      for (int side = 0; side < 2; ++side)
        wr_.track.rhs(x + L.track + 4 * side, -(wf[side]->Q() - ws.load.static_load[side]), f[side],
                      vf[side], dx + L.track + 4 * side);
  }

  // Inverse of the inertia tensor restricted to the free rotations (zero rows/columns for held ones).
  static std::array<double, 9> free_inverse(const Body& b) {
    std::array<double, 9> out{};
    int idx[3], m = 0;
    for (int i = 0; i < 3; ++i)
      if (b.free[3 + i]) idx[m++] = i;
    double A[3][3];
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) A[i][j] = b.inertia[3 * idx[i] + idx[j]];
    double inv[3][3] = {{0}};
    if (m == 1) {
      inv[0][0] = 1.0 / A[0][0];
    } else if (m == 2) {
      const double det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
      inv[0][0] = A[1][1] / det, inv[1][1] = A[0][0] / det, inv[0][1] = -A[0][1] / det, inv[1][0] = -A[1][0] / det;
    } else if (m == 3) {
      const double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                         A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                         A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          const int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
          inv[i][j] = (A[i1][j1] * A[i2][j2] - A[i1][j2] * A[i2][j1]) / det;
        }
    }
    // A diagonal tensor gives 1 / I exactly as the hand-written models divide.
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) out[3 * idx[i] + idx[j]] = inv[i][j];
    return out;
  }

  void check_link(int ib) {
    const Body& b = bodies_[ib];
    if (b.parent >= ib || bodies_[b.parent].parent >= 0 || bodies_[b.parent].wheelset >= 0 || b.wheelset >= 0)
      throw std::invalid_argument("link " + b.name + ": its parent must be a body (not a link or wheelset) before it");
    if (b.axis < 0 || b.axis > 2) throw std::invalid_argument("link " + b.name + ": axis must be 0, 1 or 2");
    for (int d = 0; d < 6; ++d)
      if (b.free[d] != (d == 3 + b.axis)) throw std::invalid_argument("link " + b.name + ": one rotation, about its axis");
    links_.push_back(ib);
  }

  // The link's six motions (or rates) from its parent's and its rotation beta (slot 3 + axis of q):
  // q_L = J q_P + g beta (the header's comment). Links come after their parents.
  void place_links(double* q) const {
    for (int L : links_) {
      const Body& b = bodies_[L];
      const Body& P = bodies_[b.parent];
      double* l = q + 6 * L;
      const double* p = q + 6 * b.parent;
      const double beta = l[3 + b.axis];
      const Vec3 u = point(p, {b.cg[0] - P.cg[0], b.cg[1] - P.cg[1], b.cg[2] - P.cg[2]});
      const Vec3 g = axis_cross(b.axis, {b.cg[0] - b.pivot[0], b.cg[1] - b.pivot[1], b.cg[2] - b.pivot[2]});
      for (int i = 0; i < 3; ++i) l[i] = u[i] + g[i] * beta, l[3 + i] = p[3 + i];
      l[3 + b.axis] += beta;
    }
  }
  // The transpose: each link's forces Q_L (6) become its generalised force a . (M_L + (c_L - p) x F_L)
  // in slot 3 + axis (the others zero), and J^T Q_L is added to its parent's.
  void reduce_links(double* Q) const {
    for (auto it = links_.rbegin(); it != links_.rend(); ++it) {
      const Body& b = bodies_[*it];
      const Body& P = bodies_[b.parent];
      double* l = Q + 6 * *it;
      double* p = Q + 6 * b.parent;
      const Vec3 F{l[0], l[1], l[2]};
      const Vec3 g = axis_cross(b.axis, {b.cg[0] - b.pivot[0], b.cg[1] - b.pivot[1], b.cg[2] - b.pivot[2]});
      const double beta_force = g[0] * F[0] + g[1] * F[1] + g[2] * F[2] + l[3 + b.axis];
      apply(p, {b.cg[0] - P.cg[0], b.cg[1] - P.cg[1], b.cg[2] - P.cg[2]}, F, 1.0);
      for (int i = 0; i < 3; ++i) p[3 + i] += l[3 + i];
      for (int i = 0; i < 6; ++i) l[i] = 0.0;
      l[3 + b.axis] = beta_force;
    }
  }
  // The unit axis a (0 x, 1 y, 2 z) cross r.
  static Vec3 axis_cross(int axis, const Vec3& r) {
    if (axis == 0) return {0.0, -r[2], r[1]};
    if (axis == 1) return {r[2], 0.0, -r[0]};
    return {-r[1], r[0], 0.0};
  }
  // The inverse of the mass matrix of the free coordinates (with links: coupled).
  void invert_mass() {
    const std::vector<double> M = mass_matrix();
    const int n = 6 * static_cast<int>(bodies_.size());
    Eigen::MatrixXd A(n_coords_, n_coords_);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (coord_[i] >= 0 && coord_[j] >= 0) A(coord_[i], coord_[j]) = M[static_cast<size_t>(i) * n + j];
    Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive())
      throw std::invalid_argument("the mass matrix of the free coordinates is not positive definite");
    const Eigen::MatrixXd inv = ldlt.solve(Eigen::MatrixXd::Identity(n_coords_, n_coords_));
    mass_inverse_.assign(inv.data(), inv.data() + inv.size());  // symmetric: column-major = row-major
  }

  // Displacement (or velocity) of the point r of a body with coordinates p (x y z roll pitch yaw).
  static Vec3 point(const double* p, const Vec3& r) {
    return {p[0] + p[4] * r[2] - p[5] * r[1], p[1] + p[5] * r[0] - p[3] * r[2], p[2] + p[3] * r[1] - p[4] * r[0]};
  }
  // Add force F at point r to the generalised forces Q (6) of a body.
  static void apply(double* Q, const Vec3& r, const Vec3& F, double sign) {
    Q[0] += sign * F[0], Q[1] += sign * F[1], Q[2] += sign * F[2];
    Q[3] += sign * (r[1] * F[2] - r[2] * F[1]);
    Q[4] += sign * (r[2] * F[0] - r[0] * F[2]);
    Q[5] += sign * (r[0] * F[1] - r[1] * F[0]);
  }

  // The one loop over the elements: their forces into Q (6 per body); with e (the internal states),
  // their rates into de; without, the series elements act as their dampers alone.
  void accumulate(const double* pos, const double* vel, const double* e, double* Q, double* de) const {
    static const double zero[6] = {0, 0, 0, 0, 0, 0};
    for (const Element& el : elements_) {
      const double* pa = el.body_a >= 0 ? pos + 6 * el.body_a : zero;
      const double* va = el.body_a >= 0 ? vel + 6 * el.body_a : zero;
      const double* pb = el.body_b >= 0 ? pos + 6 * el.body_b : zero;
      const double* vb = el.body_b >= 0 ? vel + 6 * el.body_b : zero;
      Vec3 F{0, 0, 0};  // force on A (-F on B)
      if (el.kind == ElementKind::anti_roll_bar) {
        const double M = -(el.k[0] * (pa[3] - pb[3]) + el.c[0] * (va[3] - vb[3]));
        if (el.body_a >= 0) Q[6 * el.body_a + 3] += M;
        if (el.body_b >= 0) Q[6 * el.body_b + 3] -= M;
        continue;
      }
      const Vec3 ua = point(pa, el.ra), ub = point(pb, el.rb), wa = point(va, el.ra), wb = point(vb, el.rb);
      const Vec3 d{ua[0] - ub[0], ua[1] - ub[1], ua[2] - ub[2]}, dv{wa[0] - wb[0], wa[1] - wb[1], wa[2] - wb[2]};
      if (el.kind == ElementKind::spring_damper) {
        for (int i = 0; i < 3; ++i) F[i] = -(el.k[i] * d[i] + el.c[i] * dv[i]);
      } else {
        const double s = el.n[0] * d[0] + el.n[1] * d[1] + el.n[2] * d[2];
        const double sv = el.n[0] * dv[0] + el.n[1] * dv[1] + el.n[2] * dv[2];
        double T;  // tension
        if (el.kind == ElementKind::spring_table) {
          T = el.table.at(s);
        } else if (el.kind == ElementKind::series && e && el.k[0] > 0.0) {
          T = el.k[0] * (s - e[el.state]);
          de[el.state] = el.damper_rate(T);
        } else {
          T = el.damper_tension(sv);
          if (el.kind == ElementKind::series && e) de[el.state] = -e[el.state] / kUnusedRelaxation;  // rigidly attached
        }
        for (int i = 0; i < 3; ++i) F[i] = -T * el.n[i];
      }
      if (el.body_a >= 0) apply(Q + 6 * el.body_a, el.ra, F, 1.0);
      if (el.body_b >= 0) apply(Q + 6 * el.body_b, el.rb, F, -1.0);
    }
  }

  void evaluate(double t, const double* x, double V, double* dx, WheelsetForces* wout,
                std::array<double, 2>* pen = nullptr) const {
    const int nb = static_cast<int>(bodies_.size());
    double pos[6 * kMaxBodies], vel[6 * kMaxBodies], Q[6 * kMaxBodies];
    const double* v = x + n_coords_;
    for (int i = 0; i < 6 * nb; ++i) {
      const int c = coord_[i];
      pos[i] = c >= 0 ? x[c] : 0.0;
      vel[i] = c >= 0 ? v[c] : 0.0;
      Q[i] = 0.0;
    }
    place_links(pos);
    place_links(vel);
    const double* spin = x + 2 * n_coords_ + n_internal_;
    double* dspin = dx + 2 * n_coords_ + n_internal_;
    for (size_t n = 0; n < wheelsets_.size(); ++n) {
      const Wheelset& ws = wheelsets_[n];
      const Body& b = bodies_[ws.body];
      double* p = pos + 6 * ws.body;
      double* w = vel + 6 * ws.body;
      RailInput r;
      if (track_) r = rail_input(t, V, b.cg[0], static_cast<int>(n) + 1);
      double* q = Q + 6 * ws.body;
      if (ws.linear) {  // relative to the track centreline and the rails' velocity (alignment)
        const LinearWheelsetForces f = linear_wheelset_forces(ws.law, V, p[1] - r.a, w[1] - r.va, p[5], w[5]);
        q[1] += f.Fy;
        q[5] += f.Mz;
        dspin[n] = -spin[n] / kUnusedRelaxation;
        if (wout) wout[n] = WheelsetForces{};
        continue;
      }
      WheelsetForces c;
      if (loaded_[n].on) {
        loaded_forces(n, V, x, r, p, w, q, spin[n], dx, c, pen ? pen[n].data() : nullptr);
        dspin[n] = spin_ == Spin::dynamic ? c.spin_torque / b.inertia[4] : -spin[n] / kUnusedRelaxation;
        if (wout) wout[n] = c;
        continue;
      }
      try {
        c = wheelset_forces(*sources_[ws.source], r0_[n], V, p[1], w[1], p[5], w[5], wr_.G, wr_.mu, wr_.creep, spin_,
                            spin[n], track_ ? &r : nullptr);
      } catch (const ModelDomainError& e) {
        throw ModelDomainError("wheelset " + b.name + ": " + e.what());
      }
      p[3] = c.roll, w[3] = c.roll_rate;  // roll held: it follows the contact geometry
      q[1] += c.Fy;
      q[5] += c.Mz;
      if (wr_.gyroscopic) q[5] -= b.inertia[4] * (V / r0_[n] + c.spin) * c.roll_rate;
      dspin[n] = spin_ == Spin::dynamic ? c.spin_torque / b.inertia[4] : -spin[n] / kUnusedRelaxation;
      if (wout) wout[n] = c;
    }
    double* de = dx + 2 * n_coords_;
    for (int i = 0; i < n_internal_; ++i) de[i] = 0.0;
    accumulate(pos, vel, x + 2 * n_coords_, Q, de);
    for (int i = 0; i < n_coords_; ++i) dx[i] = v[i];
    if (!links_.empty()) {  // the coupled mass matrix: dv = M^-1 f, f the generalised forces
      reduce_links(Q);
      double f[6 * kMaxBodies];
      for (int i = 0; i < 6 * nb; ++i)
        if (coord_[i] >= 0) f[coord_[i]] = Q[i];
      for (int i = 0; i < n_coords_; ++i) {
        const double* row = mass_inverse_.data() + static_cast<size_t>(i) * n_coords_;
        double a = 0.0;
        for (int j = 0; j < n_coords_; ++j) a += row[j] * f[j];
        dx[n_coords_ + i] = a;
      }
      return;
    }
    for (int ib = 0; ib < nb; ++ib) {
      const Body& b = bodies_[ib];
      const double* q = Q + 6 * ib;
      for (int d = 0; d < 3; ++d)
        if (coord_[6 * ib + d] >= 0) dx[n_coords_ + coord_[6 * ib + d]] = q[d] / b.mass;
      const std::array<double, 9>& J = rotation_inverse_[ib];
      for (int i = 0; i < 3; ++i) {
        const int c = coord_[6 * ib + 3 + i];
        if (c < 0) continue;
        double a = 0.0;
        for (int j = 0; j < 3; ++j)
          if (J[3 * i + j] != 0.0) a += J[3 * i + j] * q[3 + j];
        dx[n_coords_ + c] = a;
      }
    }
  }

  std::vector<Body> bodies_;
  std::vector<Wheelset> wheelsets_;
  std::vector<Element> elements_;
  WheelRail wr_;
  std::vector<std::shared_ptr<const contact::ContactSource>> sources_;
  std::vector<AccelerationOutput> accelerations_;
  std::vector<int> coord_;  // 6 per body
  std::vector<std::array<double, 9>> rotation_inverse_;
  std::vector<double> r0_;
  std::vector<int> links_;             // indices of the link bodies, in order
  std::vector<double> mass_inverse_;   // with links: inverse mass matrix of the free coordinates, row-major
  std::vector<Loaded> loaded_;
  int n_coords_ = 0, n_internal_ = 0, n_track_ = 0;
  Spin spin_ = Spin::held;
};

}  // namespace railhopf::vehicle
