// SPDX-License-Identifier: MIT
#include "ltsg/governor/prediction.hpp"

#include <gtest/gtest.h>

#include "ltsg/sim/mission.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::governor {
namespace {

TEST(Prediction, ReproducesTheExecutedTrajectoryBitForBit) {
  // With t_back held, the plant and the prediction run the same code on the same times.
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  sim::MissionOptions opts;
  opts.duration_periods = 0.2;
  opts.update_every_steps = 1000000;  // never update: t_back stays at its initial value
  TsgGovernor gov(model, testing::ShippedScenario("leo").tsg, &testing::ShippedCertificate("leo"));
  const sim::MissionResult r = sim::RunMission(model, &gov, testing::NominalDeputy("leo"), opts);
  ASSERT_FALSE(r.trajectory.empty());
  const long k0 = 100;
  const int n = 500;
  State x = r.trajectory[k0].deputy;
  for (int j = 0; j < n; ++j) {
    x = model.Propagate(x, model.Control(k0 + j, x, r.t_back_initial_s));
  }
  EXPECT_EQ(x, r.trajectory[k0 + n].deputy);
  const PredictionResult p =
      PredictClosedLoop(model, k0, r.trajectory[k0].deputy, r.t_back_initial_s, n);
  EXPECT_TRUE(p.feasible);
  EXPECT_EQ(p.steps, n);
}

TEST(Prediction, StopsAtTheFirstViolation) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  const State x0 = testing::NominalDeputy("leo");
  const PredictionResult p = PredictClosedLoop(model, 0, x0, 0.0);  // straight at the Chief
  EXPECT_FALSE(p.feasible);
  EXPECT_EQ(p.violation, constraints::Violation::kLosCone);
  EXPECT_GT(p.violation_step, 0);
  EXPECT_LT(p.steps, model.horizon_steps());
  EXPECT_EQ(p.steps, p.violation_step);
}

TEST(Prediction, FullHorizonCoversOnePeriod) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  EXPECT_EQ(model.horizon_steps(), static_cast<int>(std::ceil(model.period_s())));
  // A Deputy sitting on its virtual target tracks it for the whole period.
  const double s = -6.0;
  const State x0 = model.ephemeris().StateAt(s);  // X_v(0) = X_c(0 + s)
  const PredictionResult p = PredictClosedLoop(model, 0, x0, s);
  EXPECT_TRUE(p.feasible);
  EXPECT_EQ(p.steps, model.horizon_steps());
}

TEST(Prediction, SaturatedUntilIsOnePastTheLastSaturatedStep) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  const double s = -6.0;
  const State on_target = model.ephemeris().StateAt(s);
  EXPECT_EQ(PredictClosedLoop(model, 0, on_target, s).saturated_until, 0);
  // 0.5 km off the virtual target: the thrust saturates first, then the loop turns linear.
  State x0 = on_target;
  x0[0] += 0.5;
  const int n = 2000;
  const PredictionResult p = PredictClosedLoop(model, 0, x0, s, n);
  const double u_max = model.options().constraints.u_max_km_s2;
  int expected = 0;
  State x = x0;
  State e;
  for (int j = 0; j < p.steps; ++j) {
    const Vector3 u = model.Control(j, x, s, nullptr, &e);
    GainMatrix K;
    model.VirtualTarget(j, s, &K);
    if ((K * e).norm() > u_max) expected = j + 1;
    x = model.Propagate(x, u);
  }
  EXPECT_GT(expected, 0);
  EXPECT_LT(expected, p.steps);
  EXPECT_EQ(p.saturated_until, expected);
}

TEST(Prediction, NonFiniteStateIsInfeasible) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  State x0 = testing::NominalDeputy("leo");
  x0[4] = std::numeric_limits<double>::infinity();
  const PredictionResult p = PredictClosedLoop(model, 0, x0, -10.0);
  EXPECT_FALSE(p.feasible);
  EXPECT_EQ(p.violation, constraints::Violation::kNonFinite);
}

}  // namespace
}  // namespace ltsg::governor
