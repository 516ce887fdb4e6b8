// Wheel-rail forces on a wheelset from a contact source: creepages, a creep law per wheel (Kalker's
// linear theory, Shen-Hedrick-Elkins, FASTSIM or Polach: railhopf/creep/laws.hpp), transformation to the track frame, and the lateral
// components of the normal forces (Gao, Li & True, eqs. 1-8; Kaas-Petersen 1986; True 1993).
// Shared by every model with tabulated or fitted contact (cooperrider, car17, wheelset) and the C ABI.
//
// Track frame: x forward, y towards the left rail, z up; yaw psi positive anticlockwise from
// above, roll positive lifting the left wheel. Contact angles positive when the normal leans
// towards the track centre, measured in the track frame as railhopf's contact sources give them
// (the paper's delta +- phi: the wheelset roll is already in them). A source without roll (RSGEO
// tables: NaN) gives roll 0. Wheel spin Omega: held at V / r0 (r0 the centred rolling radius), or
// free (Spin): quasi-static or a state of the model.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "railhopf/contact/source.hpp"
#include "railhopf/creep/laws.hpp"
#include "railhopf/normal_contact.hpp"
#include "railhopf/track.hpp"

namespace railhopf {

// The forces of one contact patch: in its contact plane (as the creep law gives them), its
// creepages and normal load.
struct PatchForces {
  double Fx = 0, Fy = 0, Mz = 0;        // creep forces [N] and spin moment [N m] in the patch's contact plane
  double xi_x = 0, xi_y = 0, xi_sp = 0;  // creepages [-], [-], [1/m]
  double N = 0;                          // normal load [N]
  double angle = 0, position = 0, radius = 0;  // contact angle [rad], lateral position [m], rolling radius [m]
};

struct WheelForces {
  double Fx = 0, Fy = 0, Mz = 0;  // creep forces [N] and spin moment [N m] in the track frame
  double Ny = 0, Nz = 0;          // lateral and vertical components of the normal force [N]
  double Fz = 0;                  // vertical component of the lateral creep force (inclined contact plane) [N]
  double wear = 0;                // wear number T gamma = |Fx xi_x + Fy xi_y| in the contact plane [N]
  int patches = 1;                // patches the sums are over (1: the equivalent contact)
  std::array<PatchForces, contact::kMaxPatches> patch{};  // each patch's forces, patch[0 .. patches)
  double Y() const { return Fy + Ny; }  // guiding force: lateral component of the rail's force on the wheel [N]
  double Q() const { return Nz + Fz; }  // wheel load: its vertical component [N]
};

struct WheelsetForces {
  double Fy = 0;           // total lateral force on the wheelset [N]
  double Mz = 0;           // total yaw moment about the wheelset centre [N m]
  double roll = 0;         // wheelset roll angle [rad]
  double roll_rate = 0;    // its rate d(roll)/dy * dy/dt [rad/s]
  double spin = 0;         // deviation of the rotation speed from V / r0 [rad/s]
  double spin_torque = 0;  // moment of the longitudinal creep forces about the axle [N m] (speeds the rotation up)
  WheelForces left, right;
};

// How a model treats the wheelset's rotation speed Omega (docs/models/cooperrider.md, "Wheel spin"):
// held at V / r0 (the published form of the paper models); free and quasi-static (Omega where the
// longitudinal creep forces exert no moment about the axle, for every state); free and dynamic
// (Omega = V / r0 + a state of the model, Iwy dOmega/dt = spin_torque).
enum class Spin { held = 0, quasi_static = 1, dynamic = 2 };

// The spin mode of a model parameter `spin` (0, 1 or 2); std::invalid_argument otherwise.
inline Spin spin_mode(double value) {
  if (value == 0.0) return Spin::held;
  if (value == 1.0) return Spin::quasi_static;
  if (value == 2.0) return Spin::dynamic;
  throw std::invalid_argument("spin = " + number_text(value) +
                              " must be 0 (rotation held at V / r0), 1 (free, quasi-static) or 2 (free, dynamic)");
}

// Centred rolling radius [m]: the mean of both wheels' radii at y = 0.
inline double centred_radius(const contact::ContactSource& src) {
  const contact::ContactState c = src.at(0.0);
  return 0.5 * (c.left.radius + c.right.radius);
}

// The normal loads of a wheelset whose vertical and roll motion is free (railhopf/vehicle/wheel_load.hpp):
// each wheel's normal force [N] from its penetration, and the wheelset's roll rate relative to the
// rails [rad/s] (the state's, not the contact geometry's).
struct WheelLoads {
  double N[2] = {0.0, 0.0};  // left, right
  double roll_rate = 0.0;
};

// The creep patch of a wheel's contact (its ellipse, load and Kalker coefficients).
inline creep::Patch patch(const contact::WheelContact& w, double G, double mu) {
  return {w.a, w.b, w.normal_force, mu, G, w.c11, w.c22, w.c23, w.c33};
}

// Forces on a wheelset at lateral displacement y [m], velocity vy [m/s], yaw psi [rad] and yaw
// rate vpsi [rad/s] at speed V [m/s]. G: shear modulus [Pa]; mu: adhesion coefficient;
// law: the creep law (FASTSIM from its table, Polach with constant friction); mode and spin [rad/s]: the rotation speed (Spin; spin is
// the model's state for Spin::dynamic and ignored otherwise). Throws ModelDomainError outside the
// source's range.
//
// rail (optional): the track irregularities under this wheelset (railhopf/track.hpp). Then each
// wheel's contact is evaluated at the wheelset's displacement relative to its own rail: the left
// wheel at y - a - g/2, the right one at y - a + g/2 (alignment a, gauge widening g), the wheelset
// roll relative to the track plane is the mean of the two (the source's roll at each), and the
// lateral creepage uses the velocity relative to the rails, vy - da/dt. out.roll and out.roll_rate
// are then absolute (the track's cross level c added), and the resultant lateral force is turned
// from the rolled track plane to the level frame: Fy - (Q_l + Q_r) sin c (the wheel forces Y, Q
// stay in the track plane). Without rail the equations are the ideal track's, unchanged.
//
// loads (optional): the wheels' normal forces from their penetrations and the relative roll rate;
// each patch is carried to its load (contact::scale_patch: semi-axes as N^(1/3)) and a wheel without
// load (lifted off) has no creep forces.
inline WheelsetForces wheelset_forces(const contact::ContactSource& src, double r0, double V, double y, double vy,
                                      double psi, double vpsi, double G, double mu, creep::Law law,
                                      Spin mode = Spin::held, double spin = 0.0, const RailInput* rail = nullptr,
                                      const WheelLoads* loads = nullptr) {
  const double h = 1e-6;  // roll derivative by central differences of the (C2) source
  contact::ContactState c;
  double roll, vroll;
  if (!rail) {
    c = src.at(y);
    const bool has_roll = std::isfinite(c.roll);
    roll = has_roll ? c.roll : 0.0;
    const double droll = has_roll && !loads ? (src.at(y + h).roll - src.at(y - h).roll) / (2 * h) : 0.0;
    vroll = droll * vy;
  } else {
    const double yl = y - rail->a - 0.5 * rail->g, yr = y - rail->a + 0.5 * rail->g;
    const double vl = vy - rail->va - 0.5 * rail->vg, vr = vy - rail->va + 0.5 * rail->vg;
    const contact::ContactState cl = src.at(yl), cr = src.at(yr);
    c = cl;
    c.right = cr.right;
    c.right_patches = cr.right_patches;
    c.right_patch = cr.right_patch;
    const bool has_roll = std::isfinite(cl.roll) && std::isfinite(cr.roll);
    roll = has_roll ? 0.5 * (cl.roll + cr.roll) : 0.0;
    vroll = has_roll && !loads ? 0.5 * ((src.at(yl + h).roll - src.at(yl - h).roll) / (2 * h) * vl +
                              (src.at(yr + h).roll - src.at(yr - h).roll) / (2 * h) * vr)
                     : 0.0;
    vy -= rail->va;  // creepages: velocity relative to the rails
  }
  if (loads) vroll = loads->roll_rate;
  const double cpsi = std::cos(psi), spsi = std::sin(psi);
  WheelsetForces out;
  out.roll = rail ? roll + rail->c : roll;
  out.roll_rate = rail ? vroll + rail->vc : vroll;
  // Each wheel's patches: those the source keeps apart, or its equivalent contact as one patch.
  constexpr int kP = contact::kMaxPatches;
  contact::WheelContact w[2][kP];
  int count[2];
  creep::Coefficients coefficients[2][kP];
  for (int side = 0; side < 2; ++side) {
    const int kept = side == 0 ? c.left_patches : c.right_patches;
    count[side] = kept > 0 ? std::min(kept, kP) : 1;
    for (int k = 0; k < count[side]; ++k) {
      w[side][k] = kept > 0 ? (side == 0 ? c.left_patch[k] : c.right_patch[k]) : (side == 0 ? c.left : c.right);
      // Cubic splines overshoot next to a contact-point jump of a table (flange root, flank): a
      // semi-axis or load interpolated below zero there is taken as zero (no creep coefficient).
      w[side][k].a = std::max(w[side][k].a, 0.0);
      w[side][k].b = std::max(w[side][k].b, 0.0);
      if (kept > 0) w[side][k].normal_force = std::max(w[side][k].normal_force, 0.0);
    }
    // A wheel that carries its load (railhopf/normal_contact.hpp): its normal force shared among its
    // patches as the table shares it, each patch's semi-axes scaled with its share as N^(1/3).
    if (loads) {
      double tabulated = 0.0;
      for (int k = 0; k < count[side]; ++k) tabulated += w[side][k].normal_force;
      for (int k = 0; k < count[side]; ++k)
        contact::scale_patch(w[side][k], count[side] == 1 ? loads->N[side]
                                         : tabulated > 0.0 ? loads->N[side] * w[side][k].normal_force / tabulated : 0.0);
    }
    for (int k = 0; k < count[side]; ++k) coefficients[side][k] = w[side][k].creep_coefficients(G);
  }
  // Creep forces in each patch's contact plane at rotation speed Omega [rad/s] (Gao, Li & True eq. 2
  // creepages: longitudinal, lateral in the contact plane, spin, each at the patch's own radius,
  // angle and position); their moment about the axle.
  creep::Forces f[2][kP];
  double xi[2][kP][3];  // longitudinal, lateral and spin creepage of each patch
  double scale[2][kP];  // saturated / linear force magnitude of each patch
  auto creep_forces = [&](double Omega) {
    double torque = 0.0;
    for (int side = 0; side < 2; ++side) {
      const double s = side == 0 ? 1.0 : -1.0;  // left +, right -
      for (int k = 0; k < count[side]; ++k) {
        const contact::WheelContact& p = w[side][k];
        const double arm = s * p.position;  // lateral distance of the contact point [m], > 0
        const double ct = std::cos(p.angle), st = std::sin(p.angle);
        const double xi_x = (V - s * arm * vpsi - p.radius * Omega) / V;
        const double xi_y = (vy + p.radius * vroll - V * psi) / (V * ct);
        const double xi_sp = (vpsi * ct - s * Omega * st) / V;
        const creep::Forces lin = creep::kalker_linear(coefficients[side][k], xi_x, xi_y, xi_sp);
        xi[side][k][0] = xi_x, xi[side][k][1] = xi_y, xi[side][k][2] = xi_sp;
        creep::Forces& fk = f[side][k];
        if (loads && !(loads->N[side] > 0.0)) fk = creep::Forces{0.0, 0.0, 0.0};  // lifted off
        else if (law == creep::Law::she) fk = creep::shen_hedrick_elkins(lin, mu, p.normal_force);
        else if (law == creep::Law::linear) fk = lin;
        else fk = creep::forces(law, patch(p, G, mu), xi_x, xi_y, xi_sp, creep::LawOptions{false, {}, {}, V});
        if (mode == Spin::quasi_static) {
          const double F0 = std::hypot(lin.Fx, lin.Fy);
          scale[side][k] = F0 > 0.0 ? std::hypot(fk.Fx, fk.Fy) / F0 : 1.0;
        }
        torque -= p.radius * fk.Fx;  // a force -x at the contact point, r below the axle, speeds it up
      }
    }
    return torque;
  };
  double Omega = V / r0 + (mode == Spin::dynamic ? spin : 0.0);
  double torque = creep_forces(Omega);
  if (mode == Spin::quasi_static) {
    // The moment falls with Omega: a first step with the linear law's slope (dFx/dOmega = f33 r / V
    // per patch, times its saturation; exact for linear creep, whose moment is linear in Omega),
    // then secant steps, which converge fast also where saturation flattens the slope.
    double slope = 0.0;
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < count[side]; ++k)
        slope -= scale[side][k] * coefficients[side][k].f33 * w[side][k].radius * w[side][k].radius / V;
    for (int it = 0; it < 30 && slope < 0.0 && std::isfinite(slope); ++it) {
      const double step = -torque / slope;
      const double previous = torque;
      Omega += step;
      torque = creep_forces(Omega);
      if (std::fabs(step) <= 1e-14 * std::fabs(Omega) || torque == 0.0) break;
      slope = (torque - previous) / step;
    }
  }
  out.spin = Omega - V / r0;
  out.spin_torque = torque;
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;
    WheelForces& wf = side == 0 ? out.left : out.right;
    wf.patches = count[side];
    for (int k = 0; k < count[side]; ++k) {
      const contact::WheelContact& p = w[side][k];
      const creep::Forces& fk = f[side][k];
      const double arm = s * p.position;
      const double tilt = p.angle;  // contact-plane inclination in the track frame
      const double ct = std::cos(tilt), st = std::sin(tilt);
      // To the track frame (Gao, Li & True eq. 8).
      const double Fx = fk.Fx * cpsi - fk.Fy * ct * spsi;
      const double Fy = fk.Fx * spsi + fk.Fy * ct * cpsi;
      wf.Fx += Fx;
      wf.Fy += Fy;
      wf.Mz += fk.Mz * ct;
      // Normal force (Gao, Li & True eq. 1): the rail pushes the wheel towards the track centre.
      const double Ny = -s * p.normal_force * st;
      wf.Ny += Ny;
      wf.Nz += p.normal_force * ct;
      // The lateral creep force acts along the inclined contact plane, direction (cos t, s sin t).
      wf.Fz += s * fk.Fy * st;
      wf.wear += std::fabs(fk.Fx * xi[side][k][0] + fk.Fy * xi[side][k][1]);
      wf.patch[k] = {fk.Fx, fk.Fy, fk.Mz, xi[side][k][0], xi[side][k][1], xi[side][k][2], p.normal_force,
                     p.angle, p.position, p.radius};
      out.Fy += Fy + Ny;
      // Yaw moment: longitudinal forces at y = +-arm, lateral ones at x = -+arm psi (yawed contact).
      out.Mz += -s * arm * Fx + fk.Mz * ct - s * arm * psi * (Fy + Ny);
    }
  }
  if (rail) out.Fy -= (out.left.Q() + out.right.Q()) * std::sin(rail->c);
  return out;
}

// The textbook linear wheelset on a cone (Garg & Dukkipati 1984, ch. 7; srt6): Kalker's linear creep
// with given coefficients and the gravitational stiffness of the conical tread. lam: equivalent
// conicity [1]; a: half distance of the contact points [m]; r0: rolling radius [m]; WA: axle load [N].
struct LinearWheelset {
  double lam = 0, a = 0, r0 = 0, WA = 0;
  creep::Coefficients f;
};

struct LinearWheelsetForces {
  double Fy = 0, Mz = 0;  // lateral force [N] and yaw moment [N m] on the wheelset
};

// Forces at lateral displacement yr [m] relative to the track centreline and velocity vyr [m/s]
// relative to the rails, yaw psi [rad], yaw rate vpsi [rad/s], speed V [m/s]. Creepages: lateral
// dy/V - psi, spin dpsi/V, longitudinal -(a dpsi/V + lam y/r0) on the left wheel (the opposite on the right).
inline LinearWheelsetForces linear_wheelset_forces(const LinearWheelset& w, double V, double yr, double vyr,
                                                   double psi, double vpsi) {
  const creep::Forces c = creep::kalker_linear(w.f, 0.0, vyr / V - psi, vpsi / V);
  const double Fy_creep = 2.0 * c.Fy;
  const double Mz_creep = 2.0 * c.Mz - 2.0 * w.a * w.f.f33 * (w.a * vpsi / V + w.lam * yr / w.r0);
  // Gravitational stiffness of the conical tread (Garg & Dukkipati 1984, eq. 7.10).
  const double Fy_grav = -w.WA * w.lam / w.a * yr;
  const double Mz_grav = w.a * w.WA * w.lam * psi;
  return {Fy_creep + Fy_grav, Mz_creep + Mz_grav};
}

}  // namespace railhopf
