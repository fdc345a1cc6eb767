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
  auto dist = [&](double sh) {
    return (Position(model.ephemeris().StateAt(sh)) - Position(x0)).norm();
  };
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

// The LEO orbit with the +V-bar constraints, and a Deputy 30 km ahead of the Chief.
ClosedLoopModel PlusVbarLeo() {
  const config::Scenario& sc = testing::ShippedScenario("leo");
  ClosedLoopOptions o = sc.closed_loop;
  o.constraints.approach = constraints::ApproachSide::kPlusVbar;
  return ClosedLoopModel(sc.chief, o);
}
State AheadOfTheChief(const ClosedLoopModel& model, double distance_km) {
  const double tau = distance_km / Velocity(model.ChiefAt(0)).norm();
  return model.ephemeris().StateAt(tau) + (State() << 0.2, -0.3, 0.1, 0, 0, 0).finished();
}

TEST(TsgBisection, ThePlusVbarInitialShiftIsPositiveAndNeverWrapsRoundTheOrbit) {
  const ClosedLoopModel model = PlusVbarLeo();
  const State x0 = AheadOfTheChief(model, 30.0);
  const InitialShiftSummary s = FindInitialShift(model, 0, x0, {});
  ASSERT_TRUE(s.feasible) << s.message;
  EXPECT_GT(s.t_back_s, 0.0);
  EXPECT_LT(s.t_back_s, 10.0);  // ~30 km / 7.7 km/s, not almost a period (the wrap)
  EXPECT_GE(s.t_back_s, s.closest_shift_s);
  EXPECT_TRUE(PredictClosedLoop(model, 0, x0, s.t_back_s).feasible);
  // The same Deputy under the -V-bar constraints has no shift within half a period, and the
  // message says which side it is on.
  const ClosedLoopModel& minus = testing::ShippedModel("leo");
  TsgOptions o;
  o.initial_search_step_s = 50.0;  // the search is long; the verdict is the point here
  const InitialShiftSummary m = FindInitialShift(minus, 0, x0, o);
  EXPECT_FALSE(m.feasible);
  EXPECT_NE(m.message.find("half a period"), std::string::npos) << m.message;
  EXPECT_NE(m.message.find("ahead of the Chief"), std::string::npos) << m.message;
  EXPECT_NE(m.message.find("+vbar"), std::string::npos) << m.message;
}

TEST(TsgBisection, PlusVbarUpdatesWalkTheShiftDownToZero) {
  const ClosedLoopModel model = PlusVbarLeo();
  const TsgBisection tsg(model, {});
  State x = AheadOfTheChief(model, 30.0);
  const InitialShiftSummary init = FindInitialShift(model, 0, x, {});
  ASSERT_TRUE(init.feasible);
  VerifiedShift held;
  held.Record(0, x, init.t_back_s, init.prediction);
  for (long k = 0; k < 3000 && held.t_back_s() != 0.0; ++k) {
    if (k > 0 && k % 10 == 0) {
      const double prev = held.t_back_s();
      const UpdateSummary u = tsg.Update(k, x, &held);
      EXPECT_LE(u.t_back_s, prev);
      EXPECT_GE(u.t_back_s, 0.0);
      EXPECT_FALSE(u.unverified);
    }
    x = model.Propagate(x, model.Control(k, x, held.t_back_s()));
    ASSERT_EQ(model.constraints().CheckState(model.ChiefAt(k + 1), x),
              constraints::Violation::kNone);
  }
  EXPECT_EQ(held.t_back_s(), 0.0);
}

TEST(TsgBisection, AStartInsideTheContactRadiusIsDocked) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  State x0 = model.ChiefAt(0);
  x0[0] += 0.004;  // 4 m from the Chief, at rest relative to it
  const InitialShiftSummary s = FindInitialShift(model, 0, x0, {});
  EXPECT_TRUE(s.feasible);
  EXPECT_TRUE(s.docked);
  EXPECT_FALSE(s.unverified);
  EXPECT_EQ(s.t_back_s, 0.0);
  EXPECT_NE(s.message.find("already docked"), std::string::npos) << s.message;
  // At the Chief with the LEO start's 43 m/s: a hard contact, above contact_speed_km_s, is no
  // docking and has no shift.
  State fast = model.ChiefAt(0);
  fast.tail<3>() += Vector3(-0.0350, -0.0066, -0.0234);
  const InitialShiftSummary f = FindInitialShift(model, 0, fast, {});
  EXPECT_FALSE(f.feasible);
  EXPECT_FALSE(f.docked);
  EXPECT_NE(f.message.find("hard contact"), std::string::npos) << f.message;
  // At 9 m/s, below the bound, it is docked, but the zero shift's prediction leaves the contact
  // radius and the cone, and says so.
  State slow = model.ChiefAt(0);
  slow.tail<3>() += Vector3(-0.009, 0.0, 0.0);
  const InitialShiftSummary w = FindInitialShift(model, 0, slow, {});
  EXPECT_TRUE(w.feasible);
  EXPECT_TRUE(w.docked);
  EXPECT_TRUE(w.unverified) << w.message;
  EXPECT_NE(w.message.find("does not verify"), std::string::npos) << w.message;
}

TEST(TsgBisection, UpdatesAreFeasibleMonotoneAndWithinTheIterationBound) {
  // Along real trajectories: every dispersed LEO start, the first 40 updates.
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  const config::Scenario& sc = testing::ShippedScenario("leo");
  const TsgBisection tsg(model, sc.tsg, &testing::ShippedCertificate("leo"));
  for (std::uint64_t run = 0; run < 3; ++run) {
    const sim::DispersedStart d =
        sim::DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion, sc.tsg, 11, run);
    ASSERT_TRUE(d.accepted);
    VerifiedShift held;
    held.Record(0, d.deputy_eci, d.initial_shift.t_back_s, d.initial_shift.prediction);
    State x = d.deputy_eci;
    for (long k = 0; k < 400; ++k) {
      const double t_back = held.t_back_s();
      if (k > 0 && k % 10 == 0 && t_back < 0.0) {
        const UpdateSummary u = tsg.Update(k, x, &held);
        EXPECT_GE(u.t_back_s, t_back);
        EXPECT_LE(u.t_back_s, 0.0);
        const int bound = static_cast<int>(std::ceil(std::log2(-t_back / sc.tsg.tolerance_s))) + 1;
        EXPECT_LE(u.iterations, std::min(bound, sc.tsg.max_iterations));
        if (u.t_back_s != t_back) {
          EXPECT_TRUE(PredictClosedLoop(model, k, x, u.t_back_s).feasible);
        }
        // The bisection is tight: a shift one tolerance closer to 0 does not verify.
        if (u.t_back_s < 0.0 && u.termination == UpdateSummary::Termination::kImproved) {
          EXPECT_FALSE(
              PredictClosedLoop(model, k, x, std::min(0.0, u.t_back_s + 2 * sc.tsg.tolerance_s))
                  .feasible);
        }
        EXPECT_EQ(u.predictions, u.iterations + 1);  // zero test + midpoints
        // The plant is the model: the kept shift's prediction is followed, never re-run.
        EXPECT_TRUE(held.current());
        EXPECT_FALSE(u.unverified);
        EXPECT_GE(u.extension_steps, 10);  // the 10 steps since the last update, followed
      }
      x = model.Propagate(x, model.Control(k, x, held.t_back_s()));
    }
  }
}

TEST(TsgBisection, ZeroIsAcceptedInOnePredictionWhenFeasible) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  const State at_chief = model.ChiefAt(0);  // already docked: t_back = 0 verifies at once
  const TsgBisection tsg(model, {});
  VerifiedShift held;
  held.Reset(-3.0);
  const UpdateSummary u = tsg.Update(0, at_chief, &held);
  EXPECT_EQ(u.t_back_s, 0.0);
  EXPECT_EQ(u.predictions, 1);
  EXPECT_EQ(u.termination, UpdateSummary::Termination::kReachedZero);
  EXPECT_FALSE(u.unverified);
  EXPECT_EQ(u.verified_until_step, std::optional<long>(model.horizon_steps()));
}

TEST(TsgBisection, AKeptShiftWithAPredictedViolationBacksOffToTheFirstVerifiedShift) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  const State x0 = testing::NominalDeputy("leo");
  TsgOptions o;
  const TsgBisection tsg(model, o);
  const PredictionResult zero = PredictClosedLoop(model, 0, x0, 0.0);
  ASSERT_FALSE(zero.feasible);  // far from the Chief
  VerifiedShift held;
  held.Record(0, x0, 0.0, zero);  // t_back = 0 in force, its violation known
  UpdateSummary s;
  tsg.Keep(0, x0, &held, &s);
  const double r = held.t_back_s();
  ASSERT_LT(r, 0.0);
  EXPECT_TRUE(PredictClosedLoop(model, 0, x0, r).feasible);
  const double j = std::log2(-r / o.tolerance_s);
  EXPECT_NEAR(j, std::round(j), 1e-9);  // r = -tol 2^j
  if (j >= 1.0) {
    EXPECT_FALSE(PredictClosedLoop(model, 0, x0, 0.5 * r).feasible);  // the one before
  }
  EXPECT_EQ(s.predictions, static_cast<int>(std::round(j)) + 1);  // the back-offs only
  tsg.Conclude(0, held, &s);
  EXPECT_FALSE(s.unverified);
  EXPECT_EQ(s.termination, UpdateSummary::Termination::kRecovered);
  // A verified kept shift is kept without a prediction.
  UpdateSummary kept;
  tsg.Keep(0, x0, &held, &kept);
  EXPECT_EQ(held.t_back_s(), r);
  EXPECT_EQ(kept.predictions, 0);
}

TEST(TsgBisection, AKeptShiftNothingCanReplaceIsFlaggedWithItsPredictedViolation) {
  // A Deputy moving at 1.7 km/s off the axis leaves the cone whatever the shift.
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  State x0 = testing::NominalDeputy("leo");
  x0.tail<3>() += Vector3(1.0, 1.0, 1.0);
  const TsgBisection tsg(model, {});
  const PredictionResult p = PredictClosedLoop(model, 0, x0, -6.0);
  ASSERT_FALSE(p.feasible);
  VerifiedShift held;
  held.Record(0, x0, -6.0, p);
  const UpdateSummary u = tsg.Update(0, x0, &held);
  EXPECT_EQ(u.t_back_s, -6.0);  // nothing verified: the shift in force stays
  EXPECT_TRUE(u.unverified);
  ASSERT_TRUE(u.predicted_violation_step.has_value());
  EXPECT_EQ(*u.predicted_violation_step, p.violation_step);
  EXPECT_EQ(u.verified_until_step, std::optional<long>(p.violation_step - 1));
}

TEST(TsgBisection, TheBudgetBoundsTheWorkAndKeepsTheBestVerifiedShift) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  const config::Scenario& sc = testing::ShippedScenario("leo");
  const State x0 = testing::NominalDeputy("leo");
  const InitialShiftSummary init = FindInitialShift(model, 0, x0, sc.tsg);
  ASSERT_TRUE(init.feasible);
  const long horizon = model.horizon_steps();
  // Fly 200 s with the initial shift, then update with budgets of 1 .. 4 horizons (full
  // verification: every acceptance costs one horizon).
  State x = x0;
  for (long k = 0; k < 200; ++k) x = model.Propagate(x, model.Control(k, x, init.t_back_s));
  TsgOptions free_o = sc.tsg;
  free_o.verification = Verification::kFull;
  VerifiedShift unbounded_held;
  unbounded_held.Record(0, x0, init.t_back_s, init.prediction);
  const UpdateSummary free_u = TsgBisection(model, free_o).Update(200, x, &unbounded_held);
  ASSERT_FALSE(free_u.budget_limited);
  for (long budget : {horizon, 2 * horizon, 4 * horizon}) {
    TsgOptions o = free_o;
    o.max_prediction_steps = budget;
    VerifiedShift held;
    held.Record(0, x0, init.t_back_s, init.prediction);
    const UpdateSummary u = TsgBisection(model, o).Update(200, x, &held);
    EXPECT_LE(u.steps, budget) << budget;
    EXPECT_TRUE(u.budget_limited || u.t_back_s == free_u.t_back_s) << budget;
    // Never an unverified shift: it is the initial one, or one that verifies from here.
    EXPECT_TRUE(u.t_back_s == init.t_back_s ||
                PredictClosedLoop(model, 200, x, u.t_back_s).feasible);
    EXPECT_GE(u.t_back_s, init.t_back_s);
    EXPECT_LE(u.t_back_s, free_u.t_back_s);  // no better than the unbounded bisection
    EXPECT_FALSE(u.unverified) << budget;    // the kept shift's extension is not budgeted
  }
}

TEST(TsgBisection, RejectsBadOptions) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  TsgOptions o;
  o.tolerance_s = 0.0;
  EXPECT_THROW(TsgBisection(model, o), std::invalid_argument);
  o = {};
  o.max_iterations = 0;
  EXPECT_THROW(TsgBisection(model, o), std::invalid_argument);
  o = {};
  o.max_prediction_steps = -1;
  EXPECT_THROW(TsgBisection(model, o), std::invalid_argument);
  const TsgBisection tsg(model, {});
  VerifiedShift wrong_side;
  wrong_side.Reset(1.0);  // -V-bar shifts are <= 0
  EXPECT_THROW(tsg.Update(0, model.ChiefAt(0), &wrong_side), std::invalid_argument);
}

}  // namespace
}  // namespace ltsg::governor
