// Wheelsets that carry their load (docs/vehicles.md, "Wheelsets with vertical and roll freedom"): the
// normal force of each wheel from its penetration into the rail, as Hertz's law has it
// (railhopf/normal_contact.hpp), for a wheelset of the vehicle assembler whose z and roll are free.
//
//   KinematicSurface  the rigid wheelset's height z0(y) and roll phi0(y) on its rails [m, rad] at the
//                     lateral displacement y [m] of a contact source: where both wheels touch without
//                     penetration. Its slopes follow from the contact geometry: a rigid motion (dy, dz,
//                     dphi) of the wheelset moves the material point of wheel s (s = +1 left, -1 right;
//                     contact point at (p_s, -r_s) from the axle centre) by (dy + r_s dphi, dz + p_s dphi),
//                     and keeping it on the rail means no motion along the contact normal
//                     n_s = (-s sin delta_s, cos delta_s):  dz + p_s dphi = s tan(delta_s) (dy + r_s dphi).
//                     dphi0/dy is the source's roll slope (or, without a roll column, the one that
//                     satisfies both wheels), dz0/dy the mean of the two wheels' equations; z0 is their
//                     integral from z0(0) = 0 (Simpson's rule on a uniform grid of the source's range,
//                     cubic Hermite interpolation with the exact slopes).
//   WheelLoad         per wheel the load-approach law N = (d / D)^(3/2) at the contact of lateral
//                     position y, D = 3 K(e) N_t^(1/3) / (2 pi E* c_t) from the table's patch (major
//                     semi-axis c_t, axis ratio sqrt(1 - e^2) = minor / major, at its normal load N_t):
//                     Hertz's approach d = 3 N K(e) / (2 pi E* c) (Johnson 1985, eqs. 4.36-4.39 with the
//                     curvatures eliminated; a circle: d = 3 N / (4 E* a)) with c growing as N^(1/3).
//                     Or, with a given static approach q0 (DYTSI's form), N = N0 (d / q0)^(3/2).
//                     The penetration d = d0 + Delta with d0 = D N0^(2/3) at the static load N0 and
//                     Delta = s sin(delta_s) r_s dphi - cos(delta_s) (dz + p_s dphi), dz and dphi the
//                     wheelset's height and roll above the kinematic surface relative to its rails.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "railhopf/contact/source.hpp"
#include "railhopf/model.hpp"

namespace railhopf::vehicle {

inline double hertz_compliance(const contact::WheelContact& w, double E, double nu);

class KinematicSurface {
 public:
  KinematicSurface() = default;
  explicit KinematicSurface(const contact::ContactSource& src, int intervals = 2000) {
    lo_ = src.y_min(), hi_ = src.y_max();
    const int n = intervals + (intervals % 2);  // even: y = 0 can be a node only if the range is symmetric
    h_ = (hi_ - lo_) / n;
    const contact::ContactState c0 = src.at(0.0);
    has_roll_ = std::isfinite(c0.roll);
    y_.resize(n + 1), z_.resize(n + 1), dz_.resize(n + 1), phi_.resize(n + 1), dphi_.resize(n + 1);
    for (int i = 0; i <= n; ++i) {
      y_[i] = lo_ + i * h_;
      slopes(src, y_[i], dz_[i], dphi_[i]);
    }
    // Integrate from the node nearest to 0 outwards, then shift so that z0(0) = phi0(0) = 0.
    const int i0 = static_cast<int>(std::lround(-lo_ / h_));
    z_[i0] = phi_[i0] = 0.0;
    auto step = [&](int from, int to) {
      double dzm, dphim;
      slopes(src, 0.5 * (y_[from] + y_[to]), dzm, dphim);
      const double dy = y_[to] - y_[from];
      z_[to] = z_[from] + dy / 6.0 * (dz_[from] + 4.0 * dzm + dz_[to]);
      phi_[to] = phi_[from] + dy / 6.0 * (dphi_[from] + 4.0 * dphim + dphi_[to]);
    };
    for (int i = i0; i < n; ++i) step(i, i + 1);
    for (int i = i0; i > 0; --i) step(i, i - 1);
    double z0, phi0, s;
    eval(0.0, z0, s, phi0, s);
    for (int i = 0; i <= n; ++i) z_[i] -= z0, phi_[i] -= phi0;
  }

  bool has_roll() const { return has_roll_; }

  // Tabulate Hertz's compliance D(y) of both wheels (hertz_compliance) on the grid, for compliance().
  void tabulate_compliance(const contact::ContactSource& src, double E, double nu) {
    for (int side = 0; side < 2; ++side) D_[side].resize(y_.size());
    for (size_t i = 0; i < y_.size(); ++i) {
      const contact::ContactState c = src.at(y_[i]);
      const contact::WheelContact* w[2] = {&c.left, &c.right};
      for (int side = 0; side < 2; ++side) {
        try {
          D_[side][i] = hertz_compliance(*w[side], E, nu);
        } catch (const ModelDomainError&) {  // no patch there (a spline's overshoot at a contact jump)
          D_[side][i] = std::numeric_limits<double>::quiet_NaN();
        }
      }
    }
  }
  // D [m / N^(2/3)] of wheel `side` (0 left, 1 right) at y, linear between the grid's nodes;
  // ModelDomainError where the table has no patch.
  double compliance(int side, double y) const {
    const double u = std::clamp((y - lo_) / h_, 0.0, static_cast<double>(y_.size() - 1));
    const size_t i = std::min(static_cast<size_t>(u), y_.size() - 2);
    const double t = u - static_cast<double>(i);
    const double D = (1.0 - t) * D_[side][i] + t * D_[side][i + 1];
    if (!std::isfinite(D))
      throw ModelDomainError("the contact table has no patch for Hertz's normal contact at y = " +
                             number_text(y * 1e3) + " mm");
    return D;
  }

  // z0 [m], its slope [1], phi0 [rad] (the roll the source gives when it has a roll column) and its slope [rad/m] at y.
  void eval(double y, double& z, double& dz, double& phi, double& dphi) const {
    const double u = std::clamp((y - lo_) / h_, 0.0, static_cast<double>(y_.size() - 1));
    const size_t i = std::min(static_cast<size_t>(u), y_.size() - 2);
    const double t = u - static_cast<double>(i);
    hermite(z_, dz_, i, t, z, dz);
    hermite(phi_, dphi_, i, t, phi, dphi);
  }

 private:
  void hermite(const std::vector<double>& f, const std::vector<double>& df, size_t i, double t, double& v,
               double& dv) const {
    const double t2 = t * t, t3 = t2 * t;
    v = (2 * t3 - 3 * t2 + 1) * f[i] + (t3 - 2 * t2 + t) * h_ * df[i] + (-2 * t3 + 3 * t2) * f[i + 1] +
        (t3 - t2) * h_ * df[i + 1];
    dv = ((6 * t2 - 6 * t) * f[i] + (3 * t2 - 4 * t + 1) * h_ * df[i] + (-6 * t2 + 6 * t) * f[i + 1] +
          (3 * t2 - 2 * t) * h_ * df[i + 1]) / h_;
  }

  // dz0/dy and dphi0/dy at y from the contact geometry (header).
  void slopes(const contact::ContactSource& src, double y, double& dz, double& dphi) const {
    const double e = 1e-6;
    const contact::ContactState c = src.at(std::clamp(y, lo_, hi_));
    const double tl = std::tan(c.left.angle), tr = std::tan(c.right.angle);
    const double pl = c.left.position, pr = c.right.position, rl = c.left.radius, rr = c.right.radius;
    if (has_roll_) {
      const double a = std::clamp(y - e, lo_, hi_), b = std::clamp(y + e, lo_, hi_);
      dphi = (src.at(b).roll - src.at(a).roll) / (b - a);
    } else {  // both wheels on their rails: tl (1 + rl phi') - pl phi' = -tr (1 + rr phi') - pr phi'
      dphi = (tl + tr) / ((pl - pr) - tl * rl - tr * rr);
    }
    dz = 0.5 * ((tl * (1.0 + rl * dphi) - pl * dphi) + (-tr * (1.0 + rr * dphi) - pr * dphi));
  }

  double lo_ = 0.0, hi_ = 0.0, h_ = 1.0;
  bool has_roll_ = false;
  std::vector<double> y_, z_, dz_, phi_, dphi_, D_[2];
};

// The normal-contact data of a wheelset with free z and roll.
struct WheelLoadLaw {
  double static_load[2] = {0.0, 0.0};  // vertical static wheel loads Q0, left and right [N]
  double E = 2.1e11, nu = 0.27;        // Young's modulus [Pa] and Poisson ratio of wheel and rail
  double static_approach = 0.0;        // > 0: the static approach q0 [m] of N = N0 (d / q0)^(3/2); 0: Hertz
  double load_limit = 10.0;            // the largest wheel load admitted, in static loads
};

// Hertz's D [m / N^(2/3)] of the patch w (its semi-axes at its normal force), d = D N^(2/3) (header).
inline double hertz_compliance(const contact::WheelContact& w, double E, double nu) {
  constexpr double kPi = 3.14159265358979323846;
  const double major = std::max(w.a, w.b), minor = std::min(w.a, w.b);
  if (!(minor > 0.0) || !(w.normal_force > 0.0))
    throw ModelDomainError("the contact table has no patch (a = " + number_text(w.a) + " m, b = " + number_text(w.b) +
                           " m, N = " + number_text(w.normal_force) + " N) for Hertz's normal contact");
  const double ratio = minor / major, e = std::sqrt(std::max(0.0, 1.0 - ratio * ratio));
  const double e_star = E / (2.0 * (1.0 - nu * nu));
  return 3.0 * std::comp_ellint_1(e) * std::cbrt(w.normal_force) / (2.0 * kPi * e_star * major);
}

}  // namespace railhopf::vehicle
