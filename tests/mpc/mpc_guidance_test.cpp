// SPDX-License-Identifier: MIT
// The MPC peer on the nominal plant (docs/peers.md): it docks, the exact constraints hold, and a
// plan that cannot be solved is flagged and replaced by the documented fallback.
#include "ltsg/mpc/mpc_guidance.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ltsg/run/governor_factory.hpp"
#include "ltsg/sim/mission.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::mpc {
namespace {

sim::MissionResult FlyNominal(const std::string& name) {
  const auto& sc = testing::ShippedScenario(name);
  const auto& model = testing::ShippedModel(name);
  MpcGuidance g(model, sc.mpc);
  return sim::RunMission(model, g, testing::NominalDeputy(name), sc.mission);
}

TEST(MpcGuidance, NominalLeoDocksWithoutViolation) {
  const sim::MissionResult r = FlyNominal("leo");
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.violations, 0);
  ASSERT_TRUE(r.contact_time_s.has_value());
  EXPECT_FALSE(r.dock_time_s.has_value());  // no shift to reach zero
  EXPECT_LE(*r.max_h1, 1e-9);
  EXPECT_LE(*r.max_h2_km_s2, 0.0);
  EXPECT_LE(r.final_distance_km, 1e-3);
  EXPECT_LE(r.final_rel_speed_km_s, 1e-5);
  EXPECT_EQ(r.lp_infeasible + r.lp_iteration_limit + r.lp_failed, 0);
  EXPECT_EQ(r.plan_fallbacks, 0);
  const long every = std::lround(testing::ShippedScenario("leo").mpc.sample_s);
  EXPECT_EQ(r.lp_solves, (r.steps + every - 1) / every);
  EXPECT_GT(r.lp_iterations, 0);
  // The executed thrust is the plan's, held between updates, inside the ball.
  double dv = 0.0;
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    dv += r.trajectory[k].u_km_s2.norm();
    EXPECT_EQ(r.trajectory[k].t_back_s, 0.0);
    if (k % static_cast<std::size_t>(every) != 0) {
      EXPECT_EQ(r.trajectory[k].u_km_s2, r.trajectory[k - 1].u_km_s2);
    }
  }
  EXPECT_NEAR(dv, r.delta_v_km_s, 1e-12);
}

// Molniya draw 92 of seed 1 once left the cone 14 m from the Chief (h1 = 3e-3 for 10 steps):
// its final braking bulged the flown path off the chord between two plan points. The midpoint
// rows keep it inside.
TEST(MpcGuidance, TheFinalBrakingStaysInTheConeBetweenPlanPoints) {
  const auto& sc = testing::ShippedScenario("molniya");
  const auto& model = testing::ShippedModel("molniya");
  const sim::DispersedStart d = run::DispersedStartOf(sc, model, 1, 92);
  sim::MissionOptions o = sc.mission;
  o.duration_periods = 0.06;  // 2600 s: contact is at 1706 s
  MpcGuidance g(model, sc.mpc);
  const sim::MissionResult r = sim::RunMission(model, g, d.deputy_eci, o);
  EXPECT_EQ(r.violations, 0);
  ASSERT_TRUE(r.contact_time_s.has_value());
  EXPECT_LT(*r.max_h1, -1e-3);
}

TEST(MpcGuidance, SameStartSameMission) {
  const sim::MissionResult a = FlyNominal("leo");
  const sim::MissionResult b = FlyNominal("leo");
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k)
    ASSERT_EQ(a.trajectory[k].deputy, b.trajectory[k].deputy) << k;
  EXPECT_EQ(a.delta_v_km_s, b.delta_v_km_s);
}

// A state on the wrong side of the Chief (ahead, for a -V-bar approach): the cone and every
// pyramid exclude it and no thrust within the box brings it back in one plan step.
State WrongSide(long k) {
  const auto& model = testing::ShippedModel("leo");
  const double range =
      2.0 * (testing::NominalDeputy("leo").head<3>() - model.ChiefAt(0).head<3>()).norm();
  State x = model.ChiefAt(k);
  x.head<3>() += range * x.tail<3>().normalized();
  return x;
}

TEST(MpcGuidance, InfeasiblePlanIsFlaggedAndFliesTheRelaxedPlan) {
  const auto& sc = testing::ShippedScenario("leo");
  MpcGuidance g(testing::ShippedModel("leo"), sc.mpc);
  ASSERT_EQ(g.Update(0, testing::NominalDeputy("leo")).solve, sim::GuidanceUpdate::Solve::kOptimal);
  const sim::GuidanceUpdate u = g.Update(30, WrongSide(30));
  EXPECT_EQ(u.solve, sim::GuidanceUpdate::Solve::kInfeasible);
  EXPECT_TRUE(u.relaxed);
  EXPECT_FALSE(u.fallback);
  EXPECT_GT(u.u_km_s2.norm(), 0.0);
  EXPECT_LE(u.u_km_s2.norm(), sc.closed_loop.constraints.u_max_km_s2);
}

TEST(MpcGuidance, UnsolvedPlanIsFlaggedAndFliesTheFallback) {
  const auto& sc = testing::ShippedScenario("leo");
  MpcOptions o = sc.mpc;
  o.relax_m_s_per_km = 0.0;  // no relaxed plan: an infeasible plan flies the fallback
  MpcGuidance g(testing::ShippedModel("leo"), o);
  ASSERT_EQ(g.Update(0, testing::NominalDeputy("leo")).solve, sim::GuidanceUpdate::Solve::kOptimal);
  const sim::GuidanceUpdate second = g.Update(30, WrongSide(30));
  EXPECT_EQ(second.solve, sim::GuidanceUpdate::Solve::kInfeasible);
  EXPECT_TRUE(second.fallback);
  EXPECT_FALSE(second.relaxed);
  // The fallback is the first plan's next inputs, inside the thrust ball, until they run out
  // (horizon - 1 of them); then zero thrust.
  EXPECT_LE(second.u_km_s2.norm(), sc.closed_loop.constraints.u_max_km_s2);
  for (long k = 2; k < o.horizon; ++k) {
    const sim::GuidanceUpdate u = g.Update(30 * k, WrongSide(30 * k));
    ASSERT_TRUE(u.fallback) << k;
    ASSERT_LE(u.u_km_s2.norm(), sc.closed_loop.constraints.u_max_km_s2);
  }
  const long last = 30L * o.horizon;
  EXPECT_EQ(g.Update(last, WrongSide(last)).u_km_s2, Vector3::Zero());
}

TEST(MpcGuidance, AnIterationLimitIsFlaggedAndFliesTheFallback) {
  const auto& sc = testing::ShippedScenario("leo");
  MpcOptions o = sc.mpc;
  o.max_iterations = 3;  // a cold plan needs about a thousand
  MpcGuidance g(testing::ShippedModel("leo"), o);
  const sim::GuidanceUpdate u = g.Update(0, testing::NominalDeputy("leo"));
  EXPECT_EQ(u.solve, sim::GuidanceUpdate::Solve::kIterationLimit);
  EXPECT_TRUE(u.fallback);
  EXPECT_EQ(u.u_km_s2, Vector3::Zero());  // no plan yet
  EXPECT_LE(u.iterations, 3);
}

TEST(MpcGuidance, RejectsASampleThatIsNotAMultipleOfTheControlPeriod) {
  const auto& model = testing::ShippedModel("leo");
  MpcOptions o;
  o.sample_s = 2.5;
  EXPECT_THROW(MpcGuidance(model, o), std::invalid_argument);
  o.sample_s = 30.0;
  o.cone_margin_deg = 25.0;
  EXPECT_THROW(MpcGuidance(model, o), std::invalid_argument);
}

TEST(MpcGuidance, AFaultyPlantIsRefused) {
  const auto& sc = testing::ShippedScenario("leo");
  const auto& model = testing::ShippedModel("leo");
  MpcGuidance g(model, sc.mpc);
  sim::MissionOptions o = sc.mission;
  o.faults.thrust_scale = 0.9;
  EXPECT_THROW(sim::RunMission(model, g, testing::NominalDeputy("leo"), o), std::invalid_argument);
}

}  // namespace
}  // namespace ltsg::mpc
