// SPDX-License-Identifier: MIT
#include "ltsg/governor/tsg_bisection.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ltsg/sim/dispersion.hpp"
#include "ltsg/sim/mission.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::governor {
namespace {

TEST(TsgBisection, InitialShiftIsTheClosestPointWhenFeasible) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  const State x0 = testing::NominalDeputy("leo");
  const InitialShiftSummary s = FindInitialShift(model, 0, x0, {});
  ASSERT_TRUE(s.feasible) << s.message;
  EXPECT_EQ(s.t_back_s, s.closest_shift_s);
  EXPECT_LT(s.t_back_s, 0.0);
  // It is a local minimum of the distance to the Chief orbit.
  auto dist = [&](double sh) { return (Position(model.ephemeris().StateAt(sh)) - Position(x0)).norm(); };
  EXPECT_LE(s.closest_distance_km, dist(s.closest_shift_s - 1e-3));
  EXPECT_LE(s.closest_distance_km, dist(s.closest_shift_s + 1e-3));
  EXPECT_TRUE(PredictClosedLoop(model, 0, x0, s.t_back_s).feasible);
}

TEST(TsgBisection, InitialStateWithNoFeasibleShiftIsReported) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  State x0 = testing::NominalDeputy("leo");
  x0.tail<3>() += Vector3(1.0, 1.0, 1.0);  // 1.7 km/s off the axis: leaves the cone at once
  TsgOptions o;
  o.initial_search_step_s = 1.0;
  const InitialShiftSummary s = FindInitialShift(model, 0, x0, o);
  EXPECT_FALSE(s.feasible);
  EXPECT_NE(s.message.find("infeasible"), std::string::npos);
  EXPECT_GT(s.predictions, 1000);
}

TEST(TsgBisection, UpdatesAreFeasibleMonotoneAndWithinTheIterationBound) {
  // Along real trajectories: every dispersed LEO start, the first 40 updates.
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  const io::Scenario& sc = testing::ShippedScenario("leo");
  const TsgBisection tsg(model, sc.tsg, &testing::ShippedCertificate("leo"));
  for (std::uint64_t run = 0; run < 3; ++run) {
    const sim::DispersedStart d =
        sim::DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion, sc.tsg, 11, run);
    ASSERT_TRUE(d.accepted);
    double t_back = d.initial_shift.t_back_s;
    State x = d.deputy_eci;
    for (long k = 0; k < 400; ++k) {
      if (k > 0 && k % 10 == 0 && t_back < 0.0) {
        const UpdateSummary u = tsg.Update(k, x, t_back);
        EXPECT_GE(u.t_back_s, t_back);
        EXPECT_LE(u.t_back_s, 0.0);
        const int bound = static_cast<int>(std::ceil(std::log2(-t_back / sc.tsg.tolerance_s))) + 1;
        EXPECT_LE(u.iterations, std::min(bound, sc.tsg.max_iterations));
        if (u.t_back_s != t_back) {
          EXPECT_TRUE(PredictClosedLoop(model, k, x, u.t_back_s).feasible);
        }
        // The bisection is tight: a shift one tolerance closer to 0 does not verify.
        if (u.t_back_s < 0.0 && u.termination == UpdateSummary::Termination::kImproved) {
          EXPECT_FALSE(PredictClosedLoop(model, k, x,
                                         std::min(0.0, u.t_back_s + 2 * sc.tsg.tolerance_s))
                           .feasible);
        }
        EXPECT_EQ(u.predictions, u.iterations + 1);  // zero test + midpoints
        t_back = u.t_back_s;
      }
      x = model.Propagate(x, model.Control(k, x, t_back));
    }
  }
}

TEST(TsgBisection, ZeroIsAcceptedInOnePredictionWhenFeasible) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  const State at_chief = model.ChiefAt(0);  // already docked: t_back = 0 verifies at once
  const TsgBisection tsg(model, {});
  const UpdateSummary u = tsg.Update(0, at_chief, -3.0);
  EXPECT_EQ(u.t_back_s, 0.0);
  EXPECT_EQ(u.predictions, 1);
  EXPECT_EQ(u.termination, UpdateSummary::Termination::kReachedZero);
}

TEST(TsgBisection, RecoveryBacksOffToTheFirstVerifiedShift) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  const State x0 = testing::NominalDeputy("leo");
  TsgOptions o;
  o.recover_held = true;
  const TsgBisection tsg(model, o);
  ASSERT_FALSE(PredictClosedLoop(model, 0, x0, 0.0).feasible);  // far from the Chief
  UpdateSummary s;
  const double r = tsg.Recover(0, x0, 0.0, true, &s);
  ASSERT_LT(r, 0.0);
  EXPECT_TRUE(PredictClosedLoop(model, 0, x0, r).feasible);
  const double j = std::log2(-r / o.tolerance_s);
  EXPECT_NEAR(j, std::round(j), 1e-9);                                   // r = -tol 2^j
  if (j >= 1.0) {
    EXPECT_FALSE(PredictClosedLoop(model, 0, x0, 0.5 * r).feasible);  // the one before
  }
  EXPECT_EQ(s.predictions, static_cast<int>(std::round(j)) + 1);
  // A feasible held shift is kept after one verification.
  UpdateSummary kept;
  EXPECT_EQ(tsg.Recover(0, x0, r, false, &kept), r);
  EXPECT_EQ(kept.predictions, 1);
}

TEST(TsgBisection, RecoveryNeverTriggersOnTheNominalPlant) {
  // The plant is the model: a kept shift stays feasible, so re-verifying it changes no shift.
  const auto& sc = testing::ShippedScenario("leo");
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  TsgOptions plain = sc.tsg, recovering = sc.tsg;
  recovering.recover_held = true;
  TsgGovernor a(model, plain, &testing::ShippedCertificate("leo"));
  TsgGovernor b(model, recovering, &testing::ShippedCertificate("leo"));
  sim::MissionOptions mo = sc.mission;
  mo.record_trajectory = false;
  const sim::MissionResult ra = sim::RunMission(model, &a, testing::NominalDeputy("leo"), mo);
  const sim::MissionResult rb = sim::RunMission(model, &b, testing::NominalDeputy("leo"), mo);
  ASSERT_EQ(ra.updates.size(), rb.updates.size());
  for (std::size_t i = 0; i < ra.updates.size(); ++i) {
    EXPECT_EQ(ra.updates[i].t_back_s, rb.updates[i].t_back_s) << i;
    EXPECT_NE(rb.updates[i].termination, UpdateSummary::Termination::kRecovered) << i;
  }
  EXPECT_EQ(ra.delta_v_km_s, rb.delta_v_km_s);
  EXPECT_GT(rb.predictions, ra.predictions);  // the re-verifications
}

TEST(TsgBisection, RejectsBadOptions) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  TsgOptions o;
  o.tolerance_s = 0.0;
  EXPECT_THROW(TsgBisection(model, o), std::invalid_argument);
  o = {};
  o.max_iterations = 0;
  EXPECT_THROW(TsgBisection(model, o), std::invalid_argument);
  const TsgBisection tsg(model, {});
  EXPECT_THROW(tsg.Update(0, model.ChiefAt(0), 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace ltsg::governor
