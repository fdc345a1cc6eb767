// SPDX-License-Identifier: MIT
#include "ltsg/sim/mission.hpp"

#include <gtest/gtest.h>

#include "testing/fixtures.hpp"

namespace ltsg::sim {
namespace {

MissionResult FlyNominal(const std::string& name, bool with_governor = true) {
  const auto& model = testing::ShippedModel(name);
  const auto& sc = testing::ShippedScenario(name);
  governor::TsgGovernor gov(model, sc.tsg, &testing::ShippedCertificate(name));
  return RunMission(model, with_governor ? &gov : nullptr, testing::NominalDeputy(name),
                    sc.mission);
}

void ExpectSpecSuccess(const MissionResult& r) {
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.violations, 0);
  ASSERT_TRUE(r.dock_time_s.has_value());
  EXPECT_LE(r.final_distance_km, 1e-3);
  EXPECT_LE(r.final_rel_speed_km_s, 1e-5);
  EXPECT_LE(r.max_h1, 1e-9);
  EXPECT_LE(r.max_h2_km_s2, 5e-4 * 1e-12);
  EXPECT_EQ(r.bisection_updates, r.active_updates);
}

TEST(Mission, NominalLeoDocksWithoutViolation) {
  const MissionResult r = FlyNominal("leo");
  ExpectSpecSuccess(r);
  EXPECT_EQ(r.trajectory.size(), static_cast<std::size_t>(r.steps));
  double dv = 0;
  for (const auto& s : r.trajectory) dv += s.u_km_s2.norm() * 1.0;
  EXPECT_NEAR(dv, r.delta_v_km_s, 1e-12);
  // t_back never decreases and reaches 0 at the dock time.
  for (std::size_t i = 1; i < r.trajectory.size(); ++i)
    EXPECT_GE(r.trajectory[i].t_back_s, r.trajectory[i - 1].t_back_s);
  EXPECT_EQ(r.trajectory.back().t_back_s, 0.0);
}

TEST(Mission, NominalMolniyaDocksWithoutViolation) { ExpectSpecSuccess(FlyNominal("molniya")); }

TEST(Mission, StrictDockingDocksAndTheSoftDockingBoundBinds) {
  const MissionResult r = FlyNominal("leo_strict_docking");
  ExpectSpecSuccess(r);
  EXPECT_GT(r.max_h3_km_s, -1e-6);  // h3 comes within 1 mm/s of its bound: it limits the approach
  EXPECT_LE(r.max_h3_km_s, 1e-9);
  EXPECT_GT(*r.dock_time_s, FlyNominal("leo").dock_time_s.value());
}

TEST(Mission, StrictDockingStallsWithTheCoarseTolerance) {
  // Issue #2: with 1e-3 s every resolvable increment overshoots h3; the approach stalls.
  const auto& model = testing::ShippedModel("leo_strict_docking");
  governor::TsgOptions o = testing::ShippedScenario("leo_strict_docking").tsg;
  o.tolerance_s = 1e-3;
  governor::TsgGovernor gov(model, o, &testing::ShippedCertificate("leo_strict_docking"));
  const MissionResult r = RunMission(model, &gov, testing::NominalDeputy("leo_strict_docking"),
                                     testing::ShippedScenario("leo_strict_docking").mission);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.violations, 0);
  EXPECT_FALSE(r.dock_time_s.has_value());
  EXPECT_GT(r.final_distance_km, 0.1);
}

TEST(Mission, WithoutTheGovernorTheLqrViolatesTheCone) {
  const MissionResult r = FlyNominal("leo", false);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, MissionStatus::kViolation);
  EXPECT_GT(r.max_h1, 0.0);
  EXPECT_EQ(r.active_updates, 0);
}

TEST(Mission, NonFiniteStartStopsWithAStatus) {
  const auto& model = testing::ShippedModel("leo");
  State x0 = testing::NominalDeputy("leo");
  x0[0] = std::nan("");
  const MissionResult r = RunMission(model, nullptr, x0, testing::ShippedScenario("leo").mission);
  EXPECT_EQ(r.status, MissionStatus::kNonFinite);
  EXPECT_EQ(r.steps, 0);
  EXPECT_TRUE(r.trajectory.empty());  // no thrust was commanded from a NaN state
}

}  // namespace
}  // namespace ltsg::sim
