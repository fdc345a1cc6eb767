// SPDX-License-Identifier: MIT
// Mission constraints (paper eqs. 7-10, SPEC §4): h1 LoS cone about the docking axis, h2 thrust
// limit (enforced by saturation), h3 soft docking, and the contact radius inside which the
// vehicles count as docked and h1, h3 are not evaluated.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "ltsg/common/types.hpp"

namespace ltsg::constraints {

/// Side of the Chief from which the Deputy approaches (SPEC §4). The docking axis is
/// d = -v_c/|v_c| for kMinusVbar (from behind, the paper's scenarios) and +v_c/|v_c| otherwise.
enum class ApproachSide { kMinusVbar, kPlusVbar };

/// Returns -1 for kMinusVbar, +1 for kPlusVbar: the sign of the docking axis along v_c and of
/// every time shift the governor flies (SPEC §5: t_back <= 0 behind the Chief, >= 0 ahead).
inline double SideSign(ApproachSide side) { return side == ApproachSide::kMinusVbar ? -1.0 : 1.0; }
/// "-vbar" or "+vbar", as scenario files name the side.
inline const char* ToString(ApproachSide side) {
  return side == ApproachSide::kMinusVbar ? "-vbar" : "+vbar";
}

struct ConstraintOptions {
  ApproachSide approach = ApproachSide::kMinusVbar;
  /// LoS half-cone angle, rad, in (0, pi/2). Paper: 20 deg.
  double cone_half_angle_rad = 20.0 * std::numbers::pi / 180.0;
  /// Thrust magnitude limit, km/s^2, > 0. Paper: 0.5 m/s^2.
  double u_max_km_s2 = 5e-4;
  /// Soft docking: active within g1_km (> 0); bound g2 |p| + g3. Paper: 5 km, 20 1/s, 1e-3 km/s.
  double g1_km = 5.0;
  double g2_1_s = 20.0;
  double g3_km_s = 1e-3;
  /// Docked inside this distance, km, >= 0 (SPEC §4: 0.01 km).
  double r_contact_km = 0.01;
  /// A contact docks only at a relative speed up to this, km/s (> 0); faster is a hard contact,
  /// a collision (docs/spec_decisions.md §4). The shipped missions make contact at 1.5 to 3.5
  /// m/s; 10 m/s is a crash on any spacecraft.
  double contact_speed_km_s = 0.01;
  /// Tightening for a governor's verification, km (>= 0): the ball of this radius around the
  /// Deputy must lie inside the cone (the cone eroded by it: its apex moves margin / sin(alpha)
  /// along the docking axis). Recorded values (Evaluate) ignore it. Scenario constraints: 0.
  double cone_margin_km = 0.0;
  /// A constraint value above this counts as a violation (SPEC §4: 1e-9).
  double violation_tol = 1e-9;
  /// |u| above u_max (1 + this) counts as a thrust violation (SPEC §4: 1e-12).
  double thrust_rel_tol = 1e-12;
  /// Throws std::invalid_argument naming the field when a value is out of range.
  void Validate() const;
};

/// Which constraint a state or control violates.
enum class Violation { kNone, kLosCone, kThrust, kSoftDocking, kNonFinite };
const char* ToString(Violation v);

/// Constraint values at one control step; NaN where a constraint is not evaluated.
struct ConstraintValues {
  double h1 = std::numeric_limits<double>::quiet_NaN();
  double h2 = std::numeric_limits<double>::quiet_NaN();
  double h3 = std::numeric_limits<double>::quiet_NaN();
  bool docked = false;
};

/// h1 = cos(alpha) - d . p_rel / |p_rel| with d the docking axis. Precondition: p_rel != 0.
double LosConeValue(const Vector3& v_chief_km_s,
                    const Vector3& p_rel_km,
                    ApproachSide side,
                    double cos_alpha);
/// h2 = |u| - u_max (km/s^2).
inline double ThrustLimitValue(const Vector3& u_km_s2, double u_max_km_s2) {
  return u_km_s2.norm() - u_max_km_s2;
}
/// h3 = |v_rel| - g2 |p_rel| - g3 (km/s), meaningful when |p_rel| <= g1.
inline double SoftDockingValue(const Vector3& p_rel_km,
                               const Vector3& v_rel_km_s,
                               double g2_1_s,
                               double g3_km_s) {
  return v_rel_km_s.norm() - g2_1_s * p_rel_km.norm() - g3_km_s;
}

/// The constraint set of one scenario. Immutable; cheap to copy.
class ConstraintSet {
 public:
  explicit ConstraintSet(const ConstraintOptions& options);

  /// Returns all values for recording (NaN where inactive: docked, or outside g1 for h3).
  ConstraintValues Evaluate(const State& chief, const State& deputy, const Vector3& u) const;

  /// Where the Deputy stands against the cone, for an error message: the docking axis, the
  /// half-angle, the Deputy's angle off the axis and its distance, e.g. "the docking axis is
  /// -V-bar (-v_c), the cone's half-angle 20 deg; the Deputy is 37.2 deg off the axis, 53.3 km
  /// from the Chief".
  std::string DescribeGeometry(const State& chief, const State& deputy) const;

  /// Returns the first state constraint (h1, h3) violated by the pair, or kNone. A non-finite
  /// deputy state is a violation (kNonFinite), never a pass. Hot path: one or two square roots.
  Violation CheckState(const State& chief, const State& deputy) const {
    if (!std::isfinite(deputy.sum())) return Violation::kNonFinite;  // any NaN or inf entry
    const Vector3 p = deputy.head<3>() - chief.head<3>();
    const double d2 = p.squaredNorm();
    if (d2 <= r_contact2_) return Violation::kNone;
    const Vector3 vc = chief.tail<3>();
    if (apex_km_ > 0.0) {  // eroded cone: the same test about the moved apex
      const double vn2 = vc.squaredNorm();
      const Vector3 q = p - (axis_sign_ * apex_km_ / std::sqrt(vn2)) * vc;
      if (!(axis_sign_ * vc.dot(q) >= cos_minus_tol_ * std::sqrt(vn2 * q.squaredNorm())))
        return Violation::kLosCone;
    } else {
      const double dot = axis_sign_ * vc.dot(p);
      // h1 <= tol  <=>  dot >= (cos a - tol) |v_c| |p|
      if (!(dot >= cos_minus_tol_ * std::sqrt(vc.squaredNorm() * d2))) return Violation::kLosCone;
    }
    if (d2 <= g1_2_) {
      const Vector3 vr = deputy.tail<3>() - chief.tail<3>();
      if (!(vr.norm() - options_.g2_1_s * std::sqrt(d2) - options_.g3_km_s <=
            options_.violation_tol))
        return Violation::kSoftDocking;
    }
    return Violation::kNone;
  }

  /// True inside the contact radius, where h1 and h3 are not evaluated.
  bool InContact(const State& chief, const State& deputy) const {
    return (deputy.head<3>() - chief.head<3>()).squaredNorm() <= r_contact2_;
  }

  /// A soft contact, what "docked" means: inside the contact radius at a relative speed up to
  /// contact_speed_km_s. Inside the radius and faster is a hard contact: a collision, never a
  /// docking.
  bool SoftContact(const State& chief, const State& deputy) const {
    return InContact(chief, deputy) &&
           (deputy.tail<3>() - chief.tail<3>()).norm() <= options_.contact_speed_km_s;
  }

  /// Returns true when |u| respects the thrust limit with the SPEC tolerance.
  bool ThrustOk(const Vector3& u) const { return u.squaredNorm() <= u_limit2_; }

  const ConstraintOptions& options() const { return options_; }

 private:
  ConstraintOptions options_;
  double axis_sign_;  // -1 for -V-bar (d = -v_c), +1 for +V-bar
  double cos_alpha_;
  double cos_minus_tol_;  // cos(alpha) - violation_tol
  double apex_km_;        // cone_margin_km / sin(alpha): apex offset of the eroded cone
  double r_contact2_;
  double g1_2_;
  double u_limit2_;
};

}  // namespace ltsg::constraints
