// SPDX-License-Identifier: MIT
#include "ltsg/governor/prediction.hpp"

#include <gtest/gtest.h>

#include "ltsg/governor/initial_shift.hpp"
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
  EXPECT_EQ(p.final_state, r.trajectory[k0 + n].deputy);  // the plant's state, bit for bit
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

// Every field of a lane's result equals the one-lane prediction's, bit for bit.
void ExpectSameResult(const PredictionResult& lane, const PredictionResult& one, double s) {
  SCOPED_TRACE(::testing::Message() << "t_back = " << s);
  EXPECT_EQ(lane.feasible, one.feasible);
  EXPECT_EQ(lane.steps, one.steps);
  EXPECT_EQ(lane.violation_step, one.violation_step);
  EXPECT_EQ(lane.violation, one.violation);
  EXPECT_EQ(lane.certified, one.certified);
  EXPECT_EQ(lane.saturated_until, one.saturated_until);
  EXPECT_EQ(lane.final_state, one.final_state);
}

// Shifts from the initial one to 0 (the first verify, the last do not), flown in 1 to 8 lanes
// from the start and from a state later in the mission, with and without the certificate.
TEST(PredictionLanes, EachLaneEqualsItsOneLanePrediction) {
  for (const char* name : {"leo", "molniya"}) {
    SCOPED_TRACE(name);
    const ClosedLoopModel& model = testing::ShippedModel(name);
    const TerminalCertificate& cert = testing::ShippedCertificate(name);
    const State x0 = testing::NominalDeputy(name);
    const InitialShiftSummary init =
        FindInitialShift(model, 0, x0, testing::ShippedScenario(name).tsg, &cert);
    ASSERT_TRUE(init.feasible);
    double shifts[kMaxLanes];
    for (int i = 0; i < kMaxLanes; ++i) shifts[i] = init.t_back_s * (1.0 - i / 7.0);
    const long k_later = 500;
    State x_later = x0;
    for (long k = 0; k < k_later; ++k) {
      x_later = model.Propagate(x_later, model.Control(k, x_later, init.t_back_s));
    }
    int feasible = 0;
    int infeasible = 0;
    for (const auto& [k0, x] : {std::pair{0L, x0}, std::pair{k_later, x_later}}) {
      for (const TerminalCertificate* c :
           {static_cast<const TerminalCertificate*>(nullptr), &cert}) {
        for (const int horizon : {model.horizon_steps(), 700}) {
          for (int n = 1; n <= kMaxLanes; ++n) {
            PredictionResult lanes[kMaxLanes];
            PredictClosedLoopLanes(model, k0, x, {shifts, static_cast<std::size_t>(n)}, horizon, c,
                                   {lanes, static_cast<std::size_t>(n)});
            for (int i = 0; i < n; ++i) {
              const PredictionResult one = PredictClosedLoop(model, k0, x, shifts[i], horizon, c);
              ExpectSameResult(lanes[i], one, shifts[i]);
              (one.feasible ? feasible : infeasible) += 1;
            }
          }
        }
      }
    }
    EXPECT_GT(feasible, 0);  // the set mixes verdicts, so lanes stop at different steps
    EXPECT_GT(infeasible, 0);
  }
}

TEST(PredictionLanes, RefusesMoreLanesThanItHas) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  double shifts[kMaxLanes + 1] = {};
  PredictionResult results[kMaxLanes + 1];
  EXPECT_THROW(PredictClosedLoopLanes(model, 0, testing::NominalDeputy("leo"), shifts,
                                      model.horizon_steps(), nullptr, results),
               std::invalid_argument);
}

}  // namespace
}  // namespace ltsg::governor
