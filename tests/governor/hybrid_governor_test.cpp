// SPDX-License-Identifier: MIT
#include "ltsg/governor/hybrid_governor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "ltsg/governor/tsg_bisection.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/sim/mission.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::governor {
namespace {

// A scripted predictor: the proposal is a function of (update number, shift in force).
class ScriptedPredictor final : public ShiftPredictor {
 public:
  explicit ScriptedPredictor(std::function<ShiftPrediction(int, double)> f) : f_(std::move(f)) {}
  void Reset() override { n_ = 0; }
  void Observe(double, const State&, const State&, double t_back_prev_s) override {
    prev_ = t_back_prev_s;
    ++n_;
  }
  ShiftPrediction Predict() override { return f_(n_, prev_); }

 private:
  std::function<ShiftPrediction(int, double)> f_;
  int n_ = 0;
  double prev_ = 0.0;
};

ShiftPrediction Propose(double s) { return {true, s, 0}; }

sim::MissionResult Fly(ShiftPredictor& p,
                       const std::string& name = "leo",
                       int n1 = 5,
                       int n2 = 3,
                       double tolerance_s = 0.0,
                       bool extrapolate = false,
                       int lanes = 1) {
  const auto& sc = testing::ShippedScenario(name);
  HybridOptions o = run::HybridOptionsOf(sc);
  if (tolerance_s > 0.0) o.tsg.tolerance_s = tolerance_s;
  o.n1 = n1;
  o.n2 = n2;
  o.extrapolate = extrapolate;
  o.lanes = lanes;
  HybridGovernor gov(testing::ShippedModel(name), p, o, &testing::ShippedCertificate(name));
  return sim::RunMission(testing::ShippedModel(name), &gov, testing::NominalDeputy(name),
                         sc.mission);
}

void ExpectSafe(const sim::MissionResult& r) {
  EXPECT_EQ(r.violations, 0);
  for (const auto& s : r.trajectory) ASSERT_TRUE(s.u_km_s2.allFinite()) << "t = " << s.t_s;
  for (std::size_t i = 1; i < r.trajectory.size(); ++i)
    ASSERT_GE(r.trajectory[i].t_back_s, r.trajectory[i - 1].t_back_s);
}

TEST(HybridGovernor, NanPredictionsAreNeverCommandedAndFallBackEveryN2Updates) {
  ScriptedPredictor p(
      [](int, double) { return Propose(std::numeric_limits<double>::quiet_NaN()); });
  const sim::MissionResult r = Fly(p, "leo", 5, 3);
  ExpectSafe(r);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_FALSE(r.initial_shift.learned);  // the NaN initial proposal fell back to the search
  EXPECT_EQ(r.learned_verified, 0);
  EXPECT_EQ(r.learned_rejected, r.active_updates);
  // Bisections exactly on updates 3, 6, 9, ... (the counter restarts after each).
  EXPECT_EQ(r.bisection_updates, r.active_updates / 3);
}

TEST(HybridGovernor, AlwaysZeroIsRejectedUntilItVerifiesAndNeverViolates) {
  ScriptedPredictor p([](int, double) { return Propose(0.0); });
  const sim::MissionResult r = Fly(p);
  ExpectSafe(r);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_GT(r.learned_rejected, 0);
  EXPECT_GT(r.bisection_updates, 0);
}

TEST(HybridGovernor, ProposalsBelowThePreviousShiftClipAndTriggerBisectionEveryN1) {
  ScriptedPredictor p([](int n, double prev) {
    return n == 1 ? ShiftPrediction{} : Propose(prev - 5.0);  // no initial proposal
  });
  const sim::MissionResult r = Fly(p, "leo", 4, 3);
  ExpectSafe(r);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.learned_verified, 0);
  EXPECT_EQ(r.learned_unchanged, r.active_updates);
  EXPECT_EQ(r.bisection_updates, r.active_updates / 4);
}

TEST(HybridGovernor, ExtrapolationReplacesBisectionsWhileTheNetworkIsStuck) {
  // The network never moves the shift; the paper's rule bisects every N1 updates. The trend of
  // those bisections, verified once per update, moves the shift in between.
  ScriptedPredictor p(
      [](int n, double prev) { return n == 1 ? ShiftPrediction{} : Propose(prev - 5.0); });
  const sim::MissionResult paper = Fly(p, "leo", 4, 3);
  const sim::MissionResult r = Fly(p, "leo", 4, 3, 0.0, true);
  ExpectSafe(r);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_EQ(paper.extrapolated_verified + paper.extrapolated_rejected, 0);
  EXPECT_GT(r.extrapolated_verified, 0);
  EXPECT_GT(r.extrapolated_rejected, 0);  // the trend overshoots, is rejected, and halves
  EXPECT_LT(2 * r.bisection_updates, paper.bisection_updates);
  // Not faster here (5670 against 4840 s): with no network at all, extrapolation defers the
  // bisections' larger jumps. With the shipped networks it docks earlier (docs/learning.md).
}

TEST(HybridGovernor, ASlowTrendGrowsInsteadOfCrawling) {
  // One tiny verified step (1e-4 s in 10 s), then the network is stuck and no bisection may run.
  // Continued at that rate the shift would need ~4e5 steps to reach 0; doubling after each
  // verified extrapolation docks within the mission.
  ScriptedPredictor p([](int n, double prev) {
    return n == 1 ? ShiftPrediction{} : Propose(n == 2 ? prev + 1e-4 : prev - 5.0);
  });
  const sim::MissionResult r = Fly(p, "leo", 1000000, 1000000, 0.0, true);
  ExpectSafe(r);
  ASSERT_EQ(r.learned_verified, 1);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.bisection_updates, 0);
  EXPECT_GT(r.extrapolated_verified, 10);
}

// A network that knows the TSG's answer b (its bisection from the same state) and proposes
// t_prev + factor (b - t_prev): factor 2 overshoots, 0.5 is timid.
class OraclePredictor final : public ShiftPredictor {
 public:
  OraclePredictor(const std::string& name, double factor)
      : model_(&testing::ShippedModel(name)),
        tsg_(*model_,
             run::HybridOptionsOf(testing::ShippedScenario(name)).tsg,
             &testing::ShippedCertificate(name)),
        factor_(factor) {}
  void Reset() override {}
  void Observe(double t_s, const State&, const State& deputy, double t_back_prev_s) override {
    k_ = std::lround(t_s / model_->dt_s());
    deputy_ = deputy;
    prev_ = t_back_prev_s;
  }
  ShiftPrediction Predict() override {
    if (prev_ == 0.0 || std::abs(prev_) >= model_->period_s()) return {};  // the initial search
    UpdateSummary s;
    PredictionResult accepted;
    const double b = tsg_.Improve(k_, deputy_, prev_, &s, &accepted);
    return Propose(prev_ + factor_ * (b - prev_));
  }

 private:
  const ClosedLoopModel* model_;
  TsgBisection tsg_;
  double factor_;
  long k_ = 0;
  State deputy_ = State::Zero();
  double prev_ = 0.0;
};

TEST(HybridGovernor, LanesCatchAnOvershootingNetworkInsideTheFeasibleSet) {
  // Twice the TSG's change: one lane is rejected whenever the boundary has moved; four lanes
  // (1/2, 1, 3/2, 2 of the proposed change) hold the TSG's answer in their first lane.
  OraclePredictor p("leo", 2.0);
  const sim::MissionResult one = Fly(p, "leo", 5, 3);
  const sim::MissionResult four = Fly(p, "leo", 5, 3, 0.0, false, 4);
  ExpectSafe(four);
  EXPECT_TRUE(four.success) << four.message;
  EXPECT_EQ(one.lane_closer_verified + one.lane_farther_verified, 0);
  EXPECT_GT(four.lane_farther_verified, 0);
  EXPECT_LT(four.learned_rejected, one.learned_rejected / 2);
  EXPECT_LT(four.bisection_updates, one.bisection_updates);
}

TEST(HybridGovernor, LanesReachTheBoundaryThatATimidNetworkFallsShortOf) {
  // Half the TSG's change: one lane verifies but lags; the fourth lane (twice the proposed
  // change) is the TSG's answer.
  OraclePredictor p("leo", 0.5);
  const sim::MissionResult one = Fly(p, "leo", 5, 3);
  const sim::MissionResult four = Fly(p, "leo", 5, 3, 0.0, false, 4);
  ExpectSafe(four);
  ASSERT_TRUE(one.success) << one.message;
  EXPECT_TRUE(four.success) << four.message;
  EXPECT_GT(four.lane_closer_verified, four.learned_verified / 2);
  EXPECT_LT(four.dock_time_s.value_or(1e300), one.dock_time_s.value_or(0.0));
}

TEST(HybridGovernor, LaddersAloneDockWithoutBisections) {
  // No network at all: every update tries the ladder (rungs from the tolerance to 0). A failed
  // ladder stands in for a bisection that found nothing, so none runs, yet the Deputy docks.
  for (const char* name : {"leo", "molniya", "leo_plus_vbar"}) {
    SCOPED_TRACE(name);
    ScriptedPredictor p([](int, double) { return ShiftPrediction{}; });
    const sim::MissionResult r = Fly(p, name, 5, 3, 0.0, false, 4);
    EXPECT_EQ(r.violations, 0);
    // The shift only moves toward 0, from either side (+V-bar: t_back >= 0 falling).
    for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
      ASSERT_LE(std::abs(r.trajectory[i].t_back_s), std::abs(r.trajectory[i - 1].t_back_s));
      ASSERT_GE(r.trajectory[i].t_back_s * r.trajectory[i - 1].t_back_s, 0.0);
    }
    EXPECT_TRUE(r.success) << r.message;
    EXPECT_EQ(r.bisection_updates, 0);
    EXPECT_GT(r.ladder_verified, 0);
    EXPECT_GT(r.ladder_rejected, 0);
    EXPECT_EQ(r.learned_held, r.active_updates);
  }
}

TEST(HybridGovernor, AStuckNetworkWithLanesNeverWaitsForTheFallback) {
  // The network never moves the shift: one lane bisects every N1 updates; with four the ladder
  // moves it or shows that the bisection could not.
  ScriptedPredictor p(
      [](int n, double prev) { return n == 1 ? ShiftPrediction{} : Propose(prev - 5.0); });
  const sim::MissionResult one = Fly(p, "leo", 5, 3);
  const sim::MissionResult four = Fly(p, "leo", 5, 3, 0.0, false, 4);
  ExpectSafe(four);
  EXPECT_TRUE(four.success) << four.message;
  EXPECT_GT(one.bisection_updates, 0);
  EXPECT_EQ(four.bisection_updates, 0);
  EXPECT_EQ(four.learned_unchanged, four.active_updates);
}

TEST(HybridGovernor, LanesOutsideOneToEightAreRefused) {
  ScriptedPredictor p([](int, double) { return Propose(0.0); });
  HybridOptions o = run::HybridOptionsOf(testing::ShippedScenario("leo"));
  for (const int lanes : {0, 9}) {
    o.lanes = lanes;
    EXPECT_THROW(
        HybridGovernor(testing::ShippedModel("leo"), p, o, &testing::ShippedCertificate("leo")),
        std::invalid_argument);
  }
}

TEST(HybridGovernor, HeldUpdatesDoNotCountTowardTheFallback) {
  ScriptedPredictor p([](int, double) { return ShiftPrediction{}; });  // window never full
  const auto& sc = testing::ShippedScenario("leo");
  HybridOptions o = run::HybridOptionsOf(sc);
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  HybridGovernor gov(model, p, o, &testing::ShippedCertificate("leo"));
  State x = testing::NominalDeputy("leo");
  const InitialShiftSummary init = gov.Initialize(0, x);
  ASSERT_TRUE(init.feasible);
  for (long k = 0; k < 200; ++k) {
    if (k > 0 && k % 10 == 0) {
      const UpdateSummary u = gov.Update(k, x);
      EXPECT_EQ(u.learned, UpdateSummary::Learned::kHeld);
      EXPECT_FALSE(u.ran_bisection);
      EXPECT_EQ(u.predictions, 0);  // the held shift's prediction is followed, not re-run
      EXPECT_GT(u.extension_steps, 0);
      EXPECT_FALSE(u.unverified);
      EXPECT_EQ(u.t_back_s, init.t_back_s);
    }
    x = model.Propagate(x, model.Control(k, x, gov.t_back_s()));
  }
}

TEST(HybridGovernor, AnOracleOfTheTsgReproducesItsShiftsWithOneVerificationEach) {
  // Fly the TSG, then propose exactly its shifts: each verifies (the same prediction the TSG
  // accepted), so no bisection runs. The zero rule (a proposal within the tolerance of 0 is tried
  // as 0) is narrowed to 1e-12 s: the TSG's own last shift can lie within 1e-3 s of 0.
  const auto& sc = testing::ShippedScenario("leo");
  TsgGovernor tsg(testing::ShippedModel("leo"), sc.tsg, &testing::ShippedCertificate("leo"));
  const sim::MissionResult ref = sim::RunMission(testing::ShippedModel("leo"), &tsg,
                                                 testing::NominalDeputy("leo"), sc.mission);
  ASSERT_TRUE(ref.success);
  std::vector<double> shifts{ref.t_back_initial_s};
  for (const auto& u : ref.updates) shifts.push_back(u.t_back_s);
  ScriptedPredictor p([&](int n, double) {
    return Propose(shifts[static_cast<std::size_t>(
        std::min<int>(n - 1, static_cast<int>(shifts.size()) - 1))]);
  });
  const sim::MissionResult r = Fly(p, "leo", 1000, 3, 1e-12);
  ExpectSafe(r);
  ASSERT_TRUE(r.success);
  EXPECT_TRUE(r.initial_shift.learned);
  EXPECT_EQ(r.bisection_updates, 0);
  EXPECT_EQ(r.learned_rejected, 0);
  ASSERT_EQ(r.dock_time_s, ref.dock_time_s);
  EXPECT_DOUBLE_EQ(r.delta_v_km_s, ref.delta_v_km_s);  // the same commanded shifts
}

TEST(HybridGovernor, RejectsBadOptions) {
  ScriptedPredictor p([](int, double) { return ShiftPrediction{}; });
  HybridOptions o = run::HybridOptionsOf(testing::ShippedScenario("leo"));
  o.n1 = 0;
  EXPECT_THROW(
      HybridGovernor(testing::ShippedModel("leo"), p, o, &testing::ShippedCertificate("leo")),
      std::invalid_argument);
}

}  // namespace
}  // namespace ltsg::governor

namespace ltsg::governor {
namespace {

// The flight-code contract of Update (shift_governor.hpp): a non-finite state is reported, not
// thrown: the shift in force is kept, the update says it is unverified, and the next finite
// state is governed again.
TEST(ShiftGovernorContract, ANonFiniteStateIsReportedUnverifiedNotThrown) {
  const auto& sc = testing::ShippedScenario("leo");
  const ClosedLoopModel& model = testing::ShippedModel("leo");
  ScriptedPredictor predictor([](int, double prev) { return Propose(prev); });
  HybridOptions ho = run::HybridOptionsOf(sc);
  TsgGovernor tsg(model, sc.tsg, &testing::ShippedCertificate("leo"));
  HybridGovernor hybrid(model, predictor, ho, &testing::ShippedCertificate("leo"));
  for (ShiftGovernor* gov : std::initializer_list<ShiftGovernor*>{&tsg, &hybrid}) {
    const State x0 = testing::NominalDeputy("leo");
    ASSERT_TRUE(gov->Initialize(0, x0).feasible);
    const double held = gov->t_back_s();
    State bad = x0;
    bad[3] = std::numeric_limits<double>::quiet_NaN();
    UpdateSummary s;
    EXPECT_NO_THROW(s = gov->Update(0, bad));
    EXPECT_TRUE(s.unverified);
    EXPECT_EQ(gov->t_back_s(), held);
    EXPECT_EQ(s.t_back_s, held);
    EXPECT_TRUE(std::isfinite(model.Control(0, x0, gov->t_back_s()).norm()));
    bad[0] = std::numeric_limits<double>::infinity();
    EXPECT_NO_THROW(s = gov->Update(0, bad));
    EXPECT_TRUE(s.unverified);
    EXPECT_EQ(gov->t_back_s(), held);
    // Back to a finite state: governed and verified again.
    EXPECT_NO_THROW(s = gov->Update(0, x0));
    EXPECT_FALSE(s.unverified);
  }
}

}  // namespace
}  // namespace ltsg::governor
