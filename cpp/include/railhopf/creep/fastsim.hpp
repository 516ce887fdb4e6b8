// Kalker's simplified theory of rolling contact on an elliptic patch: FASTSIM (Kalker 1982,
// "A fast algorithm for the simplified theory of rolling contact", VSD 11), with spin, and a
// precomputed, interpolated table of it for dynamics (in the spirit of Kalker's USETAB).
//
// The patch |x| <= a(y) = a sqrt(1 - y^2/b^2) (a in the rolling direction, material entering at
// x = +a) carries Kalker's parabolic pressure p = (2 N / (pi a b)) (1 - x^2/a^2 - y^2/b^2). The
// tangential traction grows from zero at the leading edge as the rigid slip demands, through
// Kalker's flexibility of each creepage, from his coefficients C_ij:
//   L1 = 8 a / (3 G C11), L2 = 8 a / (3 G C22), L3 = pi a sqrt(a / b) / (4 G C23),
//   dpx/dx = xi_x / L1 - xi_sp y / L3,   dpy/dx = xi_y / L2 + xi_sp x / L3   (towards the trailing edge),
// and is bounded by mu p (slip). With one flexibility per creepage the forces at small creepage
// are Kalker's linear ones for any combination of creepages (Fx = -G ab C11 xi_x, Fy = -G ab C22
// xi_y - G (ab)^1.5 C23 xi_sp; railhopf/creep.hpp signs), which keeps the linearisation of a model
// about its equilibrium (where the spin creepage is not zero) Kalker's. In full slip the force is
// mu N along (C11 xi_x, C22 xi_y) rather than along (xi_x, xi_y) (Kalker's single weighted
// flexibility keeps the slip direction but not the linear theory of combined creepages).
// Strips in y and elements along each strip by the midpoint rule.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <vector>

#include "railhopf/creep.hpp"

namespace railhopf::creep {

// One contact patch: the ellipse, its load and materials.
struct Patch {
  double a = 0.0, b = 0.0;  // semi-axes in the rolling direction and laterally [m]
  double N = 0.0;           // normal load [N]
  double mu = 0.0;          // friction coefficient [-]
  double G = 0.0;           // combined shear modulus [Pa]
  double c11 = 0.0, c22 = 0.0, c23 = 0.0, c33 = 0.0;  // Kalker's coefficients [-] (Kalker 1990, Table E.3)

  // Kalker's linear coefficients in the naming of railhopf/creep.hpp.
  Coefficients linear() const {
    const double ab = a * b;
    return {G * ab * c22, G * ab * std::sqrt(ab) * c23, G * ab * ab * c33, G * ab * c11};
  }
  bool loaded() const { return a > 0.0 && b > 0.0 && N > 0.0 && mu > 0.0 && G > 0.0; }
};

// Discretisation of FASTSIM: ny strips across the patch, nx elements along each.
struct FastsimGrid {
  int nx = 20, ny = 20;
};

// FASTSIM on the normalised patch (X = x/a, Y = y/b, tractions over mu p0, p0 = 2 N / (pi a b)):
// forces over mu N and Mz over mu N sqrt(ab), from the linear-theory force ratios
//   ux = G ab C11 xi_x / (mu N), uy = G ab C22 xi_y / (mu N), us = G (ab)^1.5 C23 xi_sp / (mu N)
// and the aspect ratio rho = a / b: dp/dX = ((3 pi / 16) ux - 2 us Y / rho, (3 pi / 16) uy + 2 us X).
// Every patch with the same (ux, uy, us, rho) gives the same ratios: the table below is built on them.
inline Forces fastsim_normalised(double ux, double uy, double us, double rho, FastsimGrid grid = {}) {
  constexpr double k = 3.0 * M_PI / 16.0;
  const double kx = k * ux, ky = k * uy, ksx = 2.0 * us / rho, ksy = 2.0 * us;
  double Fx = 0.0, Fy = 0.0, Mz = 0.0;
  const int nx = std::max(grid.nx, 1), ny = std::max(grid.ny, 1);
  const double dY = 2.0 / ny;
  for (int j = 0; j < ny; ++j) {
    const double Y = -1.0 + (j + 0.5) * dY;
    const double aY = std::sqrt(std::max(0.0, 1.0 - Y * Y));
    const double dX = 2.0 * aY / nx;
    // Tractions at the element centres X_i = aY - (i + 1/2) dX: half a step from the leading edge,
    // then whole steps; the bound there is positive, and the forces are midpoint sums.
    double px = 0.0, py = 0.0, X = aY, sx = 0.0, sy = 0.0, sm = 0.0;
    for (int i = 0; i < nx; ++i) {
      const double h = i == 0 ? 0.5 * dX : dX;
      const double Xn = X - h, Xm = 0.5 * (X + Xn);
      px -= (kx - ksx * Y) * h;
      py -= (ky + ksy * Xm) * h;
      const double bound = std::max(0.0, 1.0 - Xn * Xn - Y * Y);
      const double mag2 = px * px + py * py;
      if (mag2 > bound * bound) {
        const double s = bound / std::sqrt(mag2);
        px *= s, py *= s;
      }
      sx += px, sy += py, sm += rho * Xn * py - Y * px;
      X = Xn;
    }
    Fx += sx * dX * dY, Fy += sy * dX * dY, Mz += sm * dX * dY;
  }
  // The force is (2 / pi) mu N times the integral over the unit disc; the moment's arms x = a X,
  // y = b Y over sqrt(ab) (rho X py - Y px, times rho^-1/2).
  const double f = 2.0 / M_PI;
  return {f * Fx, f * Fy, f * Mz / std::sqrt(rho)};
}

// The force ratios of a patch (see fastsim_normalised) with its load scale.
struct Ratios {
  double ux, uy, us, rho, muN, arm;  // arm = sqrt(ab) [m]
};
inline Ratios ratios(const Patch& p, double xi_x, double xi_y, double xi_sp) {
  const double ab = p.a * p.b, muN = p.mu * p.N;
  return {p.G * ab * p.c11 * xi_x / muN, p.G * ab * p.c22 * xi_y / muN, p.G * ab * std::sqrt(ab) * p.c23 * xi_sp / muN,
          p.a / p.b, muN, std::sqrt(ab)};
}

// FASTSIM forces [N] and spin moment [N m] of a patch at creepages xi_x, xi_y [-], xi_sp [1/m].
// An unloaded patch (N, a or b zero) carries none.
inline Forces fastsim(const Patch& p, double xi_x, double xi_y, double xi_sp, FastsimGrid grid = {}) {
  if (!p.loaded()) return {0.0, 0.0, 0.0};
  const Ratios r = ratios(p, xi_x, xi_y, xi_sp);
  const Forces f = fastsim_normalised(r.ux, r.uy, r.us, r.rho, grid);
  return {f.Fx * r.muN, f.Fy * r.muN, f.Mz * r.muN * r.arm};
}

// FASTSIM tabulated over (ux, uy, us, rho) and interpolated multilinearly, in spherical
// coordinates of the vector u = (ux, uy, w), w = us spin_weight(rho) (the spin's largest slip
// over the patch as the creepages' slip weighs it): its magnitude r on q = r up to r = 4 (where
// FASTSIM saturates) and 8 - 16 / r beyond (q = 8 at full slip), the creepage's direction
// theta = atan2(uy, ux) over [0, pi/2], the spin's share phi = atan2(w, |(ux, uy)|) over
// [-pi/2, pi/2], and the aspect ratio on s = rho (rho <= 1) or 2 - 1 / rho (rho > 1) over
// [0.1, 1.9] (Kalker's table's range, clamped outside), on which the spin's terms are linear.
// The table holds F / r: it tends to FASTSIM's linear solution at r -> 0 (Kalker's linear theory
// at small creepage, exactly along each node direction) and falls as 1 / r, linearly in q, in
// full slip. The symmetries F(-u) = -F(u) and (uy, us) -> (-uy, -us) (Fy, Mz mirrored) give
// ux, uy >= 0. Each aspect-ratio slice is built once per process on its first use
// (FastsimTable::instance(), the default grid).
class FastsimTable {
 public:
  static constexpr int kMagnitude = 33, kTheta = 17, kPhi = 49, kAspect = 25;
  static constexpr double kReach = 8.0, kAspectMin = 0.1, kAspectMax = 1.9;

  static const FastsimTable& instance() {
    static const FastsimTable table(FastsimGrid{});
    return table;
  }

  explicit FastsimTable(FastsimGrid grid)
      : grid_(grid), data_(static_cast<std::size_t>(kMagnitude) * kTheta * kPhi * kAspect) {}

  // Normalised forces as fastsim_normalised gives them.
  Forces normalised(double ux, double uy, double us, double rho) const {
    const double sx = ux < 0.0 ? -1.0 : 1.0;  // F(-u) = -F(u)
    ux *= sx, uy *= sx, us *= sx;
    const double sy = uy < 0.0 ? -1.0 : 1.0;  // mirror y: Fy, Mz change sign
    uy *= sy, us *= sy;
    const double s = std::clamp(rho <= 1.0 ? rho : 2.0 - 1.0 / rho, kAspectMin, kAspectMax);
    const double w = us * spin_weight(aspect_ratio(s));
    const double c = std::sqrt(ux * ux + uy * uy), r = std::sqrt(c * c + w * w);
    if (r == 0.0) return {0.0, 0.0, 0.0};
    double fi, fj, fp, fk;
    const int i = cell(compressed(r), 0.0, kReach, kMagnitude, fi);
    const int j = cell(std::atan2(uy, ux), 0.0, 0.5 * M_PI, kTheta, fj);
    const int p = cell(std::atan2(w, c), -0.5 * M_PI, 0.5 * M_PI, kPhi, fp);
    const int k = cell(s, kAspectMin, kAspectMax, kAspect, fk);
    built(k), built(k + 1);
    Forces out{0.0, 0.0, 0.0};
    for (int corner = 0; corner < 16; ++corner) {
      const int di = corner & 1, dj = (corner >> 1) & 1, dp = (corner >> 2) & 1, dk = (corner >> 3) & 1;
      const double weight = (di ? fi : 1 - fi) * (dj ? fj : 1 - fj) * (dp ? fp : 1 - fp) * (dk ? fk : 1 - fk);
      if (weight == 0.0) continue;
      const Forces& f = data_[index(i + di, j + dj, p + dp, k + dk)];
      out.Fx += weight * f.Fx, out.Fy += weight * f.Fy, out.Mz += weight * f.Mz;
    }
    return {sx * r * out.Fx, sx * sy * r * out.Fy, sx * sy * r * out.Mz};
  }

  Forces forces(const Patch& p, double xi_x, double xi_y, double xi_sp) const {
    if (!p.loaded()) return {0.0, 0.0, 0.0};
    const Ratios r = ratios(p, xi_x, xi_y, xi_sp);
    const Forces f = normalised(r.ux, r.uy, r.us, r.rho);
    return {f.Fx * r.muN, f.Fy * r.muN, f.Mz * r.muN * r.arm};
  }

 private:
  // The table's slice of aspect ratio k, computed on its first use (thread-safe): a model's patches
  // touch a few of the 25 slices, so a process pays for those only.
  void built(int k) const {
    std::call_once(slice_built_[k], [this, k] {
      const double rho = aspect_ratio(node(k, kAspect, kAspectMin, kAspectMax));
      for (int p = 0; p < kPhi; ++p)
        for (int j = 0; j < kTheta; ++j)
          for (int i = 0; i < kMagnitude; ++i) {
            const double r = i == 0 ? 1e-9 : expanded(node(i, kMagnitude, 0.0, kReach));
            const double theta = node(j, kTheta, 0.0, 0.5 * M_PI), phi = node(p, kPhi, -0.5 * M_PI, 0.5 * M_PI);
            const double c = r * std::cos(phi);
            const Forces f = fastsim_normalised(c * std::cos(theta), c * std::sin(theta),
                                                r * std::sin(phi) / spin_weight(rho), rho, grid_);
            data_[index(i, j, p, k)] = {f.Fx / r, f.Fy / r, f.Mz / r};
          }
    });
  }
  // fastsim_normalised's largest spin slip 2 us max(1, 1 / rho) against (3 pi / 16) u of the creepages.
  static double spin_weight(double rho) { return 32.0 / (3.0 * M_PI) * std::max(1.0, 1.0 / rho); }
  static double compressed(double r) { return r <= 4.0 ? r : 8.0 - 16.0 / r; }
  static double expanded(double q) { return q <= 4.0 ? q : q >= 8.0 ? 1e9 : 16.0 / (8.0 - q); }
  static double aspect_ratio(double s) { return s <= 1.0 ? s : 1.0 / (2.0 - s); }
  static double node(int k, int n, double lo, double hi) { return lo + (hi - lo) * k / (n - 1); }
  // Lower node of the cell holding q in [lo, hi] (n nodes), and the fraction into it.
  static int cell(double q, double lo, double hi, int n, double& frac) {
    const double z = std::clamp((q - lo) / (hi - lo) * (n - 1), 0.0, static_cast<double>(n - 1));
    const int k = std::min(static_cast<int>(z), n - 2);
    frac = z - k;
    return k;
  }
  static std::size_t index(int i, int j, int p, int k) {
    return ((static_cast<std::size_t>(k) * kPhi + p) * kTheta + j) * kMagnitude + i;
  }

  FastsimGrid grid_;
  mutable std::vector<Forces> data_;
  mutable std::array<std::once_flag, kAspect> slice_built_;
};

}  // namespace railhopf::creep
