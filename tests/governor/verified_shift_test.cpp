// SPDX-License-Identifier: MIT
#include "ltsg/governor/verified_shift.hpp"

#include <gtest/gtest.h>

#include "ltsg/governor/tsg_bisection.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::governor {
namespace {

// Flies the model's own closed loop (the nominal plant) from (k0, x0) to step k with t_back held.
State Fly(const ClosedLoopModel& model, long k0, State x, long k, double t_back_s) {
  for (long j = k0; j < k; ++j) x = model.Propagate(x, model.Control(j, x, t_back_s));
  return x;
}

TEST(VerifiedShift, AnExtendedVerificationIsTheFullPredictionBitForBit) {
  // Record a prediction cut short, follow the plant, then extend: the verdict, the step of the
  // violation and the end state equal those of one prediction over the whole span.
  for (const char* name : {"leo", "molniya"}) {
    const ClosedLoopModel& model = testing::ShippedModel(name);
    const State x0 = testing::NominalDeputy(name);
    for (double s : {0.0, -1.0, -6.0}) {
      const long span = 3000;
      const PredictionResult whole = PredictClosedLoop(model, 0, x0, s, static_cast<int>(span));
      VerifiedShift held;
      held.Record(0, x0, s, PredictClosedLoop(model, 0, x0, s, 100));
      if (whole.feasible || whole.violation_step > 100) {
        long steps = 0;
        const State x = Fly(model, 0, x0, 40, s);
        ASSERT_TRUE(held.Follow(model, 40, x, &steps)) << name << " " << s;
        EXPECT_EQ(steps, 40);
        held.Extend(model, span, nullptr);
      }
      if (whole.feasible) {
        ASSERT_FALSE(held.violation_step()) << name << " " << s;
        EXPECT_EQ(held.verified_until(), std::optional<long>(span));
        EXPECT_TRUE(held.VerifiedThrough(0, span));
      } else {
        ASSERT_TRUE(held.violation_step()) << name << " " << s;
        EXPECT_EQ(*held.violation_step(), whole.violation_step) << name << " " << s;
        EXPECT_EQ(held.verified_until(), std::optional<long>(whole.violation_step - 1));
      }
    }
  }
}

TEST(VerifiedShift, AStateOffThePredictionIsStale) {
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  const State x0 = testing::NominalDeputy("leo");
  const double s = -6.0;
  VerifiedShift held;
  held.Record(0, x0, s, PredictClosedLoop(model, 0, x0, s));
  State x = Fly(model, 0, x0, 10, s);
  x[0] += 1e-12;  // a femtometre-scale difference: not the trajectory that was verified
  long steps = 0;
  EXPECT_FALSE(held.Follow(model, 10, x, &steps));
  EXPECT_FALSE(held.current());
  EXPECT_FALSE(held.VerifiedThrough(10, 1));
  EXPECT_EQ(held.Extend(model, 10 + model.horizon_steps(), nullptr), 0);  // nothing to extend
  // A caller that jumps backwards, or more than a horizon ahead, is not followed either.
  VerifiedShift back;
  back.Record(20, x0, s, PredictClosedLoop(model, 20, x0, s));
  EXPECT_FALSE(back.Follow(model, 10, x0, &steps));
}

TEST(VerifiedShift, TheTsgReverifiesAKeptShiftWhenThePlantLeavesItsPrediction) {
  // A plant that is not the model (here: a 1 mm kick) gets a full prediction from its own state.
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  const config::Scenario& sc = testing::ShippedScenario("leo");
  TsgOptions o = sc.tsg;
  o.test_zero_first = false;
  const TsgBisection tsg(model, o, &testing::ShippedCertificate("leo"));
  const State x0 = testing::NominalDeputy("leo");
  const InitialShiftSummary init = FindInitialShift(model, 0, x0, sc.tsg);
  ASSERT_TRUE(init.feasible);
  VerifiedShift on_track, kicked;
  on_track.Record(0, x0, init.t_back_s, init.prediction);
  kicked = on_track;
  const State x = Fly(model, 0, x0, 10, init.t_back_s);
  State y = x;
  y[1] += 1e-6;
  UpdateSummary a, b;
  on_track.Follow(model, 10, x, &a.extension_steps);
  kicked.Follow(model, 10, y, &b.extension_steps);
  EXPECT_TRUE(tsg.CheckHeld(10, x, &on_track, &a));
  EXPECT_EQ(a.predictions, 0);  // the followed 10 steps and at most the 10-step new tail
  EXPECT_GE(a.extension_steps, 10);
  EXPECT_LE(a.extension_steps, 20);
  EXPECT_TRUE(on_track.VerifiedThrough(10, model.horizon_steps()));
  tsg.CheckHeld(10, y, &kicked, &b);
  EXPECT_EQ(b.predictions, 1);  // re-verified from the state flown
  EXPECT_TRUE(kicked.current());
  EXPECT_EQ(kicked.cursor_step(), 10);
}

}  // namespace
}  // namespace ltsg::governor
