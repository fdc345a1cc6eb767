// SPDX-License-Identifier: MIT
#include "ltsg/constraints/constraint_set.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "ltsg/common/check.hpp"

namespace ltsg::constraints {

void ConstraintOptions::Validate() const {
  LTSG_CHECK_ARG(cone_half_angle_rad > 0.0 && cone_half_angle_rad < 0.5 * std::numbers::pi,
                 "cone half angle must be in (0, 90) deg");
  LTSG_CHECK_ARG(u_max_km_s2 > 0.0 && std::isfinite(u_max_km_s2), "u_max_km_s2 must be > 0");
  LTSG_CHECK_ARG(g1_km > 0.0 && std::isfinite(g1_km), "g1_km must be > 0");
  LTSG_CHECK_ARG(g2_1_s >= 0.0 && std::isfinite(g2_1_s), "g2_1_s must be >= 0");
  LTSG_CHECK_ARG(g3_km_s >= 0.0 && std::isfinite(g3_km_s), "g3_km_s must be >= 0");
  LTSG_CHECK_ARG(r_contact_km >= 0.0 && std::isfinite(r_contact_km), "r_contact_km must be >= 0");
  LTSG_CHECK_ARG(contact_speed_km_s > 0.0 && std::isfinite(contact_speed_km_s),
                 "contact_speed_km_s must be > 0");
  LTSG_CHECK_ARG(cone_margin_km >= 0.0 && std::isfinite(cone_margin_km),
                 "cone_margin_km must be >= 0");
  LTSG_CHECK_ARG(violation_tol >= 0.0, "violation_tol must be >= 0");
  LTSG_CHECK_ARG(thrust_rel_tol >= 0.0, "thrust_rel_tol must be >= 0");
}

const char* ToString(Violation v) {
  switch (v) {
    case Violation::kNone:
      return "none";
    case Violation::kLosCone:
      return "h1 (LoS cone)";
    case Violation::kThrust:
      return "h2 (thrust)";
    case Violation::kSoftDocking:
      return "h3 (soft docking)";
    case Violation::kNonFinite:
      return "non-finite state";
  }
  return "unknown";
}

double LosConeValue(const Vector3& v_chief_km_s,
                    const Vector3& p_rel_km,
                    ApproachSide side,
                    double cos_alpha) {
  return cos_alpha -
         SideSign(side) * v_chief_km_s.dot(p_rel_km) / (v_chief_km_s.norm() * p_rel_km.norm());
}

ConstraintSet::ConstraintSet(const ConstraintOptions& options) : options_(options) {
  options.Validate();
  axis_sign_ = SideSign(options.approach);
  cos_alpha_ = std::cos(options.cone_half_angle_rad);
  cos_minus_tol_ = cos_alpha_ - options.violation_tol;
  apex_km_ = options.cone_margin_km / std::sin(options.cone_half_angle_rad);
  r_contact2_ = options.r_contact_km * options.r_contact_km;
  g1_2_ = options.g1_km * options.g1_km;
  const double u_limit = options.u_max_km_s2 * (1.0 + options.thrust_rel_tol);
  u_limit2_ = u_limit * u_limit;
}

std::string ConstraintSet::DescribeGeometry(const State& chief, const State& deputy) const {
  const Vector3 p = deputy.head<3>() - chief.head<3>();
  const Vector3 axis = axis_sign_ * chief.tail<3>().normalized();
  const double off_deg = std::atan2(p.cross(axis).norm(), p.dot(axis)) * 180.0 / std::numbers::pi;
  char text[200];  // the governor component needs Eigen only: no fmt here
  std::snprintf(text, sizeof text,
                "the docking axis is %s (%sv_c), the cone's half-angle %.4g deg; the Deputy is "
                "%.4g deg off the axis, %.4g km from the Chief",
                ToString(options_.approach), axis_sign_ < 0 ? "-" : "+",
                options_.cone_half_angle_rad * 180.0 / std::numbers::pi, off_deg, p.norm());
  return text;
}

ConstraintValues ConstraintSet::Evaluate(const State& chief,
                                         const State& deputy,
                                         const Vector3& u) const {
  ConstraintValues out;
  out.h2 = ThrustLimitValue(u, options_.u_max_km_s2);
  const Vector3 p = Position(deputy) - Position(chief);
  const Vector3 v = Velocity(deputy) - Velocity(chief);
  const double d = p.norm();
  if (d <= options_.r_contact_km) {
    out.docked = true;
    return out;
  }
  out.h1 = LosConeValue(Velocity(chief), p, options_.approach, cos_alpha_);
  if (d <= options_.g1_km) out.h3 = SoftDockingValue(p, v, options_.g2_1_s, options_.g3_km_s);
  return out;
}

}  // namespace ltsg::constraints
