// SPDX-License-Identifier: MIT
#include "ltsg/constraints/constraint_set.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ltsg::constraints {
namespace {

constexpr double kTol = 1e-14;
const double kAlpha = 20.0 * std::numbers::pi / 180.0;

// Chief at the origin of a local frame moving along +x; relative geometry is all that matters.
State Chief() {
  State c;
  c << 7000, 0, 0, 7.5, 0, 0;  // v along +x
  return c;
}

State Deputy(const Vector3& p_rel, const Vector3& v_rel = Vector3::Zero()) {
  State d = Chief();
  d.head<3>() += p_rel;
  d.tail<3>() += v_rel;
  return d;
}

TEST(ConstraintSet, DeputyOnTheDockingAxisBehindSatisfiesTheCone) {
  const ConstraintSet cs({});
  const auto h = cs.Evaluate(Chief(), Deputy({-10, 0, 0}), Vector3::Zero());
  EXPECT_NEAR(h.h1, std::cos(kAlpha) - 1.0, kTol);
  EXPECT_EQ(cs.CheckState(Chief(), Deputy({-10, 0, 0})), Violation::kNone);
  EXPECT_EQ(cs.CheckState(Chief(), Deputy({10, 0, 0})), Violation::kLosCone);  // ahead
}

TEST(ConstraintSet, ConeBoundaryIsAtTheHalfAngle) {
  const ConstraintSet cs({});
  const double in = kAlpha - 1e-6, out = kAlpha + 1e-6;
  const Vector3 p_in(-10 * std::cos(in), 10 * std::sin(in), 0);
  const Vector3 p_out(-10 * std::cos(out), 0, 10 * std::sin(out));
  EXPECT_LT(cs.Evaluate(Chief(), Deputy(p_in), Vector3::Zero()).h1, 0.0);
  EXPECT_GT(cs.Evaluate(Chief(), Deputy(p_out), Vector3::Zero()).h1, 0.0);
  EXPECT_EQ(cs.CheckState(Chief(), Deputy(p_in)), Violation::kNone);
  EXPECT_EQ(cs.CheckState(Chief(), Deputy(p_out)), Violation::kLosCone);
}

TEST(ConstraintSet, ConeMarginKeepsABallOfThatRadiusInsideTheCone) {
  ConstraintOptions o;
  o.cone_margin_km = 0.5;
  o.r_contact_km = 0.0;
  const ConstraintSet eroded(o);
  const ConstraintSet plain({});
  // At 10 km and angle theta the distance to the surface is 10 sin(alpha - theta).
  for (double theta : {0.0, 0.05, 0.1, 0.15, 0.2, 0.3}) {
    const Vector3 p(-10 * std::cos(theta), 10 * std::sin(theta), 0);
    const bool ball_inside = 10 * std::sin(kAlpha - theta) >= 0.5;
    EXPECT_EQ(eroded.CheckState(Chief(), Deputy(p)) == Violation::kNone, ball_inside) << theta;
    EXPECT_EQ(plain.CheckState(Chief(), Deputy(p)) == Violation::kNone, theta < kAlpha) << theta;
  }
  // On the axis the eroded cone starts margin / sin(alpha) behind the Chief.
  const double apex = 0.5 / std::sin(kAlpha);
  EXPECT_EQ(eroded.CheckState(Chief(), Deputy({-(apex + 1e-6), 0, 0})), Violation::kNone);
  EXPECT_EQ(eroded.CheckState(Chief(), Deputy({-(apex - 1e-6), 0, 0})), Violation::kLosCone);
  // Recorded values ignore the margin.
  EXPECT_EQ(eroded.Evaluate(Chief(), Deputy({-1, 0, 0}), Vector3::Zero()).h1,
            plain.Evaluate(Chief(), Deputy({-1, 0, 0}), Vector3::Zero()).h1);
  o.cone_margin_km = -1.0;
  EXPECT_THROW(ConstraintSet{o}, std::invalid_argument);
}

TEST(ConstraintSet, PlusVbarApproachFlipsTheDockingAxis) {
  ConstraintOptions o;
  o.approach = ApproachSide::kPlusVbar;
  const ConstraintSet cs(o);
  EXPECT_EQ(cs.CheckState(Chief(), Deputy({10, 0, 0})), Violation::kNone);
  EXPECT_EQ(cs.CheckState(Chief(), Deputy({-10, 0, 0})), Violation::kLosCone);
}

TEST(ConstraintSet, SoftDockingIsActiveOnlyWithinG1) {
  ConstraintOptions o;
  o.g2_1_s = 0.002;
  const ConstraintSet cs(o);
  // At 2 km: bound 0.002 * 2 + 0.001 = 0.005 km/s.
  EXPECT_NEAR(cs.Evaluate(Chief(), Deputy({-2, 0, 0}, {0.004, 0, 0}), Vector3::Zero()).h3,
              0.004 - 0.005, kTol);
  EXPECT_EQ(cs.CheckState(Chief(), Deputy({-2, 0, 0}, {0.004, 0, 0})), Violation::kNone);
  EXPECT_EQ(cs.CheckState(Chief(), Deputy({-2, 0, 0}, {0.006, 0, 0})), Violation::kSoftDocking);
  // Beyond g1 = 5 km the same speed is allowed and h3 is not evaluated.
  EXPECT_EQ(cs.CheckState(Chief(), Deputy({-6, 0, 0}, {0.1, 0, 0})), Violation::kNone);
  EXPECT_TRUE(std::isnan(cs.Evaluate(Chief(), Deputy({-6, 0, 0}), Vector3::Zero()).h3));
}

TEST(ConstraintSet, InsideTheContactRadiusNothingIsEvaluated) {
  const ConstraintSet cs({});  // r_contact = 0.01 km
  const State ahead_and_fast = Deputy({0.005, 0.002, 0}, {0.1, 0, 0});
  EXPECT_EQ(cs.CheckState(Chief(), ahead_and_fast), Violation::kNone);
  const auto h = cs.Evaluate(Chief(), ahead_and_fast, Vector3::Zero());
  EXPECT_TRUE(h.docked);
  EXPECT_TRUE(std::isnan(h.h1));
  EXPECT_TRUE(std::isnan(h.h3));
  // Just outside it, the same geometry violates the cone.
  EXPECT_EQ(cs.CheckState(Chief(), Deputy({0.0105, 0.002, 0})), Violation::kLosCone);
}

TEST(ConstraintSet, ThrustLimitHasTheSpecTolerance) {
  const ConstraintSet cs({});
  EXPECT_TRUE(cs.ThrustOk(Vector3(5e-4, 0, 0)));
  EXPECT_TRUE(cs.ThrustOk(Vector3(5e-4 * (1 + 5e-13), 0, 0)));
  EXPECT_FALSE(cs.ThrustOk(Vector3(5e-4 * (1 + 1e-11), 0, 0)));
  EXPECT_NEAR(ThrustLimitValue(Vector3(3e-4, 4e-4, 0), 5e-4), 0.0, 1e-19);
}

TEST(ConstraintSet, NonFiniteStateIsAViolationNeverAPass) {
  const ConstraintSet cs({});
  State d = Deputy({-10, 0, 0});
  d[1] = std::nan("");
  EXPECT_EQ(cs.CheckState(Chief(), d), Violation::kNonFinite);
  d = Deputy({-1, 0, 0}, {std::nan(""), 0, 0});
  EXPECT_NE(cs.CheckState(Chief(), d), Violation::kNone);
  EXPECT_FALSE(cs.ThrustOk(Vector3(std::nan(""), 0, 0)));
}

TEST(ConstraintSet, RejectsConeAnglesOutsideTheOpenInterval) {
  ConstraintOptions o;
  o.cone_half_angle_rad = 0.0;
  EXPECT_THROW(ConstraintSet{o}, std::invalid_argument);
  o.cone_half_angle_rad = std::numbers::pi / 2;
  EXPECT_THROW(ConstraintSet{o}, std::invalid_argument);
}

}  // namespace
}  // namespace ltsg::constraints
