// Wheel-rail contact sources for the nonlinear models: contact quantities of both wheels of a
// wheelset against its lateral displacement y [m] (positive towards the left rail, Gao, Li & True).
//
//   TableContact       C2 cubic splines through a contact table (railhopf contact, RSGEO); a
//                      symmetric table stores the left wheel only and the right wheel is its
//                      mirror image: q_right(y) = q_left(-y), position_right(y) = -position_left(-y).
//   PolynomialContact  r_left(y) = P(y), r_right(y) = P(-y), tan(delta_left) - tan(delta_right) = Q(y)
//                      with constant contact mechanics (the rigid-bogie fits of the rigid-bogie paper (2017), and the
//                      linear cone of textbook models via linear_cone()).
//
// Sign conventions: contact angles positive when the contact normal leans towards the track
// centre; roll positive lifting the left wheel; position = lateral coordinate of the contact point
// from the wheelset centre (left positive, right negative). Kalker coefficients with a the
// semi-axis in the rolling direction (Kalker 1990). A state outside the source's range gives the
// status out_of_range from evaluate() (never a crash); at() throws railhopf::ModelDomainError,
// which the integrators report as a status.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "railhopf/contact/spline.hpp"
#include "railhopf/creep.hpp"
#include "railhopf/model.hpp"

namespace railhopf::contact {

// Contact of one wheel.
struct WheelContact {
  double radius = 0.0;        // rolling radius [m]
  double angle = 0.0;         // contact angle [rad]
  double position = 0.0;      // lateral position from the wheelset centre [m]
  double normal_force = 0.0;  // static normal force [N]
  double a = 0.0;             // semi-axis in the rolling direction [m]
  double b = 0.0;             // lateral semi-axis [m]
  double c11 = 0.0, c22 = 0.0, c23 = 0.0, c33 = 0.0;  // Kalker's coefficients [-]

  // Kalker's creep coefficients f11 = G ab C11, f22 = G ab C22, f23 = G (ab)^1.5 C23,
  // f33 = G (ab)^2 C33 (Gao, Li & True, eq. 4), in the naming of railhopf/creep.hpp (Garg & Dukkipati):
  // longitudinal f33 <- G ab C11, lateral f11 <- G ab C22, lateral/spin f12 <- G (ab)^1.5 C23,
  // spin f22 <- G (ab)^2 C33. G: shear modulus [Pa].
  creep::Coefficients creep_coefficients(double G) const {
    const double ab = a * b;
    return {G * ab * c22, G * ab * std::sqrt(ab) * c23, G * ab * ab * c33, G * ab * c11};
  }
};

// Most contact patches kept apart per wheel (tread, flange root, flange).
inline constexpr int kMaxPatches = 3;

// Contact of a wheelset at lateral displacement y. left and right are each wheel's equivalent
// contact (the resultant of its patches); a source that keeps the patches apart also fills
// left_patch[0 .. left_patches) and right_patch[0 .. right_patches) (each with its own position,
// angle, rolling radius, normal load and ellipse; their loads sum to the equivalent's). With no
// patches (0, the default) the equivalent contact is the wheel's one patch.
struct ContactState {
  double y = 0.0;     // lateral displacement [m]
  double roll = 0.0;  // wheelset roll angle [rad] (NaN when the source does not know it)
  WheelContact left, right;
  int left_patches = 0, right_patches = 0;
  std::array<WheelContact, kMaxPatches> left_patch{}, right_patch{};
};

enum class ContactStatus { ok = 0, out_of_range = 1 };

// Order of the per-wheel quantities in tables and spline columns.
inline constexpr std::size_t kWheelColumns = 10;
inline const char* const kWheelColumnNames[kWheelColumns] = {
    "r", "delta", "contact", "normal", "a", "b", "c11", "c22", "c23", "c33"};

inline void unpack(const double* v, WheelContact& w) {
  w.radius = v[0], w.angle = v[1], w.position = v[2], w.normal_force = v[3], w.a = v[4], w.b = v[5];
  w.c11 = v[6], w.c22 = v[7], w.c23 = v[8], w.c33 = v[9];
}

class ContactSource {
 public:
  virtual ~ContactSource() = default;
  // Fill out at displacement y [m]; out_of_range (out untouched) outside [y_min, y_max].
  virtual ContactStatus evaluate(double y, ContactState& out) const noexcept = 0;
  virtual double y_min() const = 0;
  virtual double y_max() const = 0;

  // evaluate(), throwing railhopf::ModelDomainError outside the range (for model right-hand sides).
  ContactState at(double y) const {
    ContactState s;
    if (evaluate(y, s) != ContactStatus::ok) {
      std::ostringstream msg;
      msg << "lateral displacement y = " << y * 1e3 << " mm is outside the contact source's range [" << y_min() * 1e3
          << ", " << y_max() * 1e3 << "] mm";
      throw ModelDomainError(msg.str());
    }
    return s;
  }
};

// Contact table interpolated by C2 cubic splines.
class TableContact : public ContactSource {
 public:
  // y: increasing displacements [m]; roll: one value per y (NaN values allowed only if all NaN:
  // the roll is then unknown); left[q][i], right[q][i]: the kWheelColumns quantities in the order
  // of kWheelColumnNames. Without right, the table is symmetric and the right wheel mirrors the
  // left one, which restricts the range to y with -y inside the table too.
  //
  // left_patches, right_patches (optional, a table that keeps the patches apart): kMaxPatches x
  // kWheelColumns columns each (patch k's quantities at [k * kWheelColumns, (k + 1) * kWheelColumns),
  // a slot without a patch carrying no load); right_patches only when right is given.
  TableContact(const std::vector<double>& y, const std::vector<double>& roll,
               const std::vector<std::vector<double>>& left,
               const std::optional<std::vector<std::vector<double>>>& right = std::nullopt,
               SplineBoundary boundary = SplineBoundary::not_a_knot,
               const std::vector<std::vector<double>>& left_patches = {},
               const std::vector<std::vector<double>>& right_patches = {})
      : symmetric_(!right.has_value()) {
    constexpr std::size_t kPatchColumns = static_cast<std::size_t>(kMaxPatches) * kWheelColumns;
    patches_ = !left_patches.empty();
    if (patches_ && (left_patches.size() != kPatchColumns ||
                     (!symmetric_ && right_patches.size() != kPatchColumns) || (symmetric_ && !right_patches.empty())))
      throw std::invalid_argument("a contact table's patches need " + std::to_string(kPatchColumns) +
                                  " columns per wheel (right ones only for an asymmetric table)");
    if (!patches_ && !right_patches.empty())
      throw std::invalid_argument("right-wheel patches without left-wheel ones");
    if (left.size() != kWheelColumns || (right && right->size() != kWheelColumns))
      throw std::invalid_argument("a contact table needs " + std::to_string(kWheelColumns) + " columns per wheel");
    if (roll.size() != y.size()) throw std::invalid_argument("the roll column needs one value per displacement");
    has_roll_ = true;
    std::size_t nan_roll = 0;
    for (double r : roll) nan_roll += std::isnan(r) ? 1 : 0;
    if (nan_roll == roll.size()) has_roll_ = false;
    else if (nan_roll) throw std::invalid_argument("the roll column has NaN values");
    std::vector<std::vector<double>> cols;
    cols.push_back(has_roll_ ? roll : std::vector<double>(y.size(), 0.0));
    for (const auto& c : left) cols.push_back(c);
    if (right)
      for (const auto& c : *right) cols.push_back(c);
    for (const auto& c : left_patches) cols.push_back(c);
    for (const auto& c : right_patches) cols.push_back(c);
    for (const auto& c : cols)
      for (double v : c)
        if (!std::isfinite(v)) throw std::invalid_argument("contact table values must be finite");
    spline_ = SplineSet(y, cols, boundary);
    lo_ = spline_.x_min(), hi_ = spline_.x_max();
    if (symmetric_) {
      lo_ = std::max(lo_, -spline_.x_max());
      hi_ = std::min(hi_, -spline_.x_min());
      if (!(hi_ > lo_)) throw std::invalid_argument("a symmetric table must cover displacements of both signs");
    }
  }

  ContactStatus evaluate(double y, ContactState& out) const noexcept override {
    if (!(y >= lo_ && y <= hi_)) return ContactStatus::out_of_range;
    constexpr std::size_t kAll = 1 + 2 * kWheelColumns + 2 * kMaxPatches * kWheelColumns;
    double v[kAll];
    spline_.eval(y, v);
    out.y = y;
    out.roll = has_roll_ ? v[0] : std::numeric_limits<double>::quiet_NaN();
    unpack(v + 1, out.left);
    const std::size_t wheels = symmetric_ ? 1 + kWheelColumns : 1 + 2 * kWheelColumns;  // start of the patches
    if (symmetric_) {
      double w[kAll];
      spline_.eval(-y, w);
      unpack(w + 1, out.right);
      out.right.position = -out.right.position;
      if (patches_)
        for (int k = 0; k < kMaxPatches; ++k) {
          unpack(w + wheels + k * kWheelColumns, out.right_patch[k]);
          out.right_patch[k].position = -out.right_patch[k].position;
        }
    } else {
      unpack(v + 1 + kWheelColumns, out.right);
      if (patches_)
        for (int k = 0; k < kMaxPatches; ++k) unpack(v + wheels + (kMaxPatches + k) * kWheelColumns, out.right_patch[k]);
    }
    if (patches_) {
      for (int k = 0; k < kMaxPatches; ++k) unpack(v + wheels + k * kWheelColumns, out.left_patch[k]);
      out.left_patches = out.right_patches = kMaxPatches;
    }
    return ContactStatus::ok;
  }

  double y_min() const override { return lo_; }
  double y_max() const override { return hi_; }
  bool symmetric() const { return symmetric_; }
  bool has_roll() const { return has_roll_; }
  bool patches() const { return patches_; }  // true: the table keeps each wheel's patches apart

 private:
  SplineSet spline_;
  bool symmetric_ = true, has_roll_ = true, patches_ = false;
  double lo_ = 0.0, hi_ = 0.0;
};

// One evaluated contact state held constant over [y - reach, y + reach] (the pose of a single
// wheelset-force evaluation, `railhopf wheelset-forces`: its roll does not vary, so the roll rate is
// zero). reach [m] > 0.
class FixedContact : public ContactSource {
 public:
  FixedContact(const ContactState& state, double reach) : state_(state), reach_(reach) {
    if (!(reach > 0.0)) throw std::invalid_argument("a fixed contact state needs a positive reach");
    for (int n : {state.left_patches, state.right_patches})
      if (n < 0 || n > kMaxPatches)
        throw std::invalid_argument("a wheel has 0 to " + std::to_string(kMaxPatches) + " patches, got " +
                                    std::to_string(n));
  }
  ContactStatus evaluate(double y, ContactState& out) const noexcept override {
    if (!(y >= y_min() && y <= y_max())) return ContactStatus::out_of_range;
    out = state_;
    out.y = y;
    return ContactStatus::ok;
  }
  double y_min() const override { return state_.y - reach_; }
  double y_max() const override { return state_.y + reach_; }

 private:
  ContactState state_;
  double reach_;
};

// Constant contact mechanics of the polynomial and cone sources (both wheels alike).
struct ContactMechanics {
  double a = 0.0, b = 0.0;                            // semi-axes [m]
  double c11 = 0.0, c22 = 0.0, c23 = 0.0, c33 = 0.0;  // Kalker's coefficients
  double axle_load = 0.0;                             // [N]; N = (axle_load / 2) / cos(delta)
};

// r_left(y) = sum p_k y^k, r_right(y) = r_left(-y); tan(delta_left) - tan(delta_right) = sum q_k y^k
// (q odd), tan(delta_left/right) = tan_delta0 +/- Q(y)/2; positions +/- half_distance; roll from
// the rigid wheelset on its two contact points: tan(roll) = (r_left - r_right) / (2 half_distance).
class PolynomialContact : public ContactSource {
 public:
  PolynomialContact(std::vector<double> radius_coefficients, std::vector<double> tan_difference_coefficients,
                    double tan_delta0, double half_distance, ContactMechanics mechanics, double y_min, double y_max)
      : p_(std::move(radius_coefficients)), q_(std::move(tan_difference_coefficients)), t0_(tan_delta0),
        e0_(half_distance), mech_(mechanics), lo_(y_min), hi_(y_max) {
    if (p_.empty()) throw std::invalid_argument("the rolling-radius polynomial needs coefficients");
    if (!(half_distance > 0.0)) throw std::invalid_argument("half the contact distance must be positive");
    if (!(y_max > y_min)) throw std::invalid_argument("the polynomial source needs y_min < y_max");
  }

  ContactStatus evaluate(double y, ContactState& out) const noexcept override {
    if (!(y >= lo_ && y <= hi_)) return ContactStatus::out_of_range;
    const double rl = horner(p_, y), rr = horner(p_, -y), dq = 0.5 * horner(q_, y);
    out.y = y;
    out.roll = std::atan((rl - rr) / (2.0 * e0_));
    fill(rl, std::atan(t0_ + dq), e0_, out.left);
    fill(rr, std::atan(t0_ - dq), -e0_, out.right);
    return ContactStatus::ok;
  }

  double y_min() const override { return lo_; }
  double y_max() const override { return hi_; }

 private:
  static double horner(const std::vector<double>& c, double y) {
    double s = 0.0;
    for (std::size_t k = c.size(); k-- > 0;) s = s * y + c[k];
    return s;
  }
  void fill(double r, double delta, double position, WheelContact& w) const {
    w.radius = r, w.angle = delta, w.position = position;
    w.normal_force = 0.5 * mech_.axle_load / std::cos(delta);
    w.a = mech_.a, w.b = mech_.b, w.c11 = mech_.c11, w.c22 = mech_.c22, w.c23 = mech_.c23, w.c33 = mech_.c33;
  }

  std::vector<double> p_, q_;
  double t0_, e0_;
  ContactMechanics mech_;
  double lo_, hi_;
};

// The textbook linear cone: r_left/right = r0 +/- conicity y, tan(delta_left/right) =
// tan(delta0) +/- tan_slope y (tan_slope [1/m] = 0 for a constant contact angle).
inline PolynomialContact linear_cone(double r0, double conicity, double delta0, double tan_slope,
                                     double half_distance, ContactMechanics mechanics, double y_min, double y_max) {
  return PolynomialContact({r0, conicity}, {0.0, 2.0 * tan_slope}, std::tan(delta0), half_distance, mechanics,
                           y_min, y_max);
}

}  // namespace railhopf::contact
