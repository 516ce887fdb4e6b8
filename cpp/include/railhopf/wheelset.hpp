// Wheel-rail forces on a wheelset from a contact source: creepages, Kalker linear creep with
// optional Shen-Hedrick-Elkins saturation, transformation to the track frame, and the lateral
// components of the normal forces (seed 001, eqs. 1-8; Kaas-Petersen 1986; True 1993).
// Shared by every model with tabulated or fitted contact (cooperrider, car17).
//
// Track frame: x forward, y towards the left rail, z up; yaw psi positive anticlockwise from
// above, roll positive lifting the left wheel. Contact angles positive when the normal leans
// towards the track centre, measured in the track frame as railhopf's contact sources give them
// (the seed's delta +- phi: the wheelset roll is already in them). A source without roll (RSGEO
// tables: NaN) gives roll 0. Wheel spin Omega = V / r0, r0 the centred rolling radius.
#pragma once

#include <algorithm>
#include <cmath>

#include "railhopf/contact/source.hpp"
#include "railhopf/creep.hpp"

namespace railhopf {

struct WheelForces {
  double Fx = 0, Fy = 0, Mz = 0;  // creep forces [N] and spin moment [N m] in the track frame
  double Ny = 0, Nz = 0;          // lateral and vertical components of the normal force [N]
  double Fz = 0;                  // vertical component of the lateral creep force (inclined contact plane) [N]
  double Y() const { return Fy + Ny; }  // guiding force: lateral component of the rail's force on the wheel [N]
  double Q() const { return Nz + Fz; }  // wheel load: its vertical component [N]
};

struct WheelsetForces {
  double Fy = 0;         // total lateral force on the wheelset [N]
  double Mz = 0;         // total yaw moment about the wheelset centre [N m]
  double roll = 0;       // wheelset roll angle [rad]
  double roll_rate = 0;  // its rate d(roll)/dy * dy/dt [rad/s]
  WheelForces left, right;
};

// Centred rolling radius [m]: the mean of both wheels' radii at y = 0.
inline double centred_radius(const contact::ContactSource& src) {
  const contact::ContactState c = src.at(0.0);
  return 0.5 * (c.left.radius + c.right.radius);
}

// Forces on a wheelset at lateral displacement y [m], velocity vy [m/s], yaw psi [rad] and yaw
// rate vpsi [rad/s] at speed V [m/s]. G: shear modulus [Pa]; mu: adhesion coefficient;
// saturate: apply Shen-Hedrick-Elkins. Throws ModelDomainError outside the source's range.
inline WheelsetForces wheelset_forces(const contact::ContactSource& src, double r0, double V, double y, double vy,
                                      double psi, double vpsi, double G, double mu, bool saturate) {
  const contact::ContactState c = src.at(y);
  const double h = 1e-6;  // roll derivative by central differences of the (C2) source
  const bool has_roll = std::isfinite(c.roll);
  const double roll = has_roll ? c.roll : 0.0;
  const double droll = has_roll ? (src.at(y + h).roll - src.at(y - h).roll) / (2 * h) : 0.0;
  const double vroll = droll * vy;
  const double Omega = V / r0;
  const double cpsi = std::cos(psi), spsi = std::sin(psi);
  WheelsetForces out;
  out.roll = roll;
  out.roll_rate = vroll;
  for (int side = 0; side < 2; ++side) {
    contact::WheelContact w = side == 0 ? c.left : c.right;
    // Cubic splines overshoot next to a contact-point jump of a table (flange root, flank): a
    // semi-axis interpolated below zero there is taken as zero (no creep coefficient).
    w.a = std::max(w.a, 0.0);
    w.b = std::max(w.b, 0.0);
    const double s = side == 0 ? 1.0 : -1.0;      // left +, right -
    const double arm = s * w.position;            // lateral distance of the contact point [m], > 0
    const double tilt = w.angle;                  // contact-plane inclination in the track frame
    const double ct = std::cos(tilt), st = std::sin(tilt);
    // Creepages (seed 001 eq. 2): longitudinal, lateral (in the contact plane), spin.
    const double xi_x = (V - s * arm * vpsi - w.radius * Omega) / V;
    const double xi_y = (vy + w.radius * vroll - V * psi) / (V * ct);
    const double xi_sp = (vpsi * ct - s * Omega * st) / V;
    creep::Forces f = creep::kalker_linear(w.creep_coefficients(G), xi_x, xi_y, xi_sp);
    if (saturate) f = creep::shen_hedrick_elkins(f, mu, w.normal_force);
    WheelForces& wf = side == 0 ? out.left : out.right;
    // To the track frame (seed 001 eq. 8).
    wf.Fx = f.Fx * cpsi - f.Fy * ct * spsi;
    wf.Fy = f.Fx * spsi + f.Fy * ct * cpsi;
    wf.Mz = f.Mz * ct;
    // Normal force (seed 001 eq. 1): the rail pushes the wheel towards the track centre.
    wf.Ny = -s * w.normal_force * st;
    wf.Nz = w.normal_force * ct;
    // The lateral creep force acts along the inclined contact plane, direction (cos t, s sin t).
    wf.Fz = s * f.Fy * st;
    out.Fy += wf.Fy + wf.Ny;
    // Yaw moment: longitudinal forces at y = +-arm, lateral ones at x = -+arm psi (yawed contact).
    out.Mz += -s * arm * wf.Fx + wf.Mz - s * arm * psi * (wf.Fy + wf.Ny);
  }
  return out;
}

}  // namespace railhopf
