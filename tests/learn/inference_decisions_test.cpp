// SPDX-License-Identifier: MIT
// Inference must not change the governor's decisions (docs/performance.md, "Inference"): along
// L-TSG missions flown with the portable double kernels, every other path (AVX2, AVX-512, single
// precision) predicts from the same windows, and its candidate shift goes through the same
// decision (unchanged, verified, rejected) as the flown one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "ltsg/governor/hybrid_governor.hpp"
#include "ltsg/governor/tsg_bisection.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/learn/network_predictor.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/sim/dispersion.hpp"
#include "ltsg/sim/mission.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::learn {
namespace {

struct Shadow {
  InferenceOptions options;
  std::unique_ptr<NetworkPredictor> predictor;
  long compared = 0;      // updates where both proposed a shift
  long flipped = 0;       // ... and took another branch
  double max_diff_s = 0;  // largest |shadow - flown| proposal, s
};

// The flown predictor, and beside it the shadows; at each Predict it replays the governor's
// branch (SPEC §6: ClipProposal, unchanged within eps, else verify) for both.
class ShadowPredictor final : public governor::ShiftPredictor {
 public:
  ShadowPredictor(const PredictorModel& pm,
                  const governor::ClosedLoopModel& model,
                  const governor::HybridOptions& o,
                  const governor::TerminalCertificate& cert,
                  std::vector<Shadow>* shadows)
      : flown_(pm, {Precision::kDouble, InstructionSet::kPortable}),
        model_(&model),
        options_(o),
        verifier_(model, o.tsg, &cert),
        shadows_(shadows) {
    for (Shadow& s : *shadows_) s.predictor = std::make_unique<NetworkPredictor>(pm, s.options);
  }
  void Reset() override {
    flown_.Reset();
    for (Shadow& s : *shadows_) s.predictor->Reset();
  }
  void Observe(double time_s,
               const State& chief,
               const State& deputy,
               double t_back_prev_s) override {
    flown_.Observe(time_s, chief, deputy, t_back_prev_s);
    for (Shadow& s : *shadows_) s.predictor->Observe(time_s, chief, deputy, t_back_prev_s);
    k_ = std::lround(time_s / model_->dt_s());
    deputy_ = deputy;
    prev_ = t_back_prev_s;
  }
  governor::ShiftPrediction Predict() override {
    const governor::ShiftPrediction p = flown_.Predict();
    const int branch = Branch(p);
    for (Shadow& s : *shadows_) {
      const governor::ShiftPrediction q = s.predictor->Predict();
      EXPECT_EQ(q.available, p.available);
      if (!p.available || !q.available) continue;
      ++s.compared;
      s.max_diff_s = std::max(s.max_diff_s, std::abs(q.t_back_s - p.t_back_s));
      if (Branch(q) != branch) ++s.flipped;
    }
    return p;
  }

 private:
  // 0 unavailable, 1 unchanged, 2 verified, 3 rejected: the hybrid rule's first decision.
  int Branch(const governor::ShiftPrediction& p) const {
    if (!p.available) return 0;
    if (!std::isfinite(p.t_back_s)) return 3;
    const double c = governor::ClipProposal(p.t_back_s, prev_, options_.tsg.tolerance_s);
    if (std::abs(c - prev_) < options_.eps_s) return 1;
    governor::UpdateSummary work;
    return verifier_.Verify(k_, deputy_, c, &work) ? 2 : 3;
  }

  NetworkPredictor flown_;
  const governor::ClosedLoopModel* model_;
  governor::HybridOptions options_;
  governor::TsgBisection verifier_;
  std::vector<Shadow>* shadows_;
  long k_ = 0;
  State deputy_ = State::Zero();
  double prev_ = 0.0;
};

std::vector<Shadow> Shadows() {
  std::vector<Shadow> out;
  for (InstructionSet isa :
       {InstructionSet::kPortable, InstructionSet::kAvx2, InstructionSet::kAvx512}) {
    if (!Supports(isa)) continue;
    for (Precision p : {Precision::kDouble, Precision::kSingle}) {
      if (isa == InstructionSet::kPortable && p == Precision::kDouble) continue;  // the flown one
      out.push_back({{p, isa}, nullptr});
    }
  }
  return out;
}

TEST(InferenceDecisions, EveryPathTakesTheFlownDecisionsOnTheShippedMissions) {
  for (const char* name : {"leo", "molniya"}) {
    const config::Scenario& sc = testing::ShippedScenario(name);
    const governor::ClosedLoopModel& model = testing::ShippedModel(name);
    const governor::TerminalCertificate& cert = testing::ShippedCertificate(name);
    const PredictorModel pm =
        io::ReadModel(testing::SourcePath(std::string("models/") + name), &sc);
    const governor::HybridOptions o = run::HybridOptionsOf(sc);
    std::vector<Shadow> shadows = Shadows();
    // Three dispersed draws of seed 1 (one under LTSG_TEST_SCALE < 0.5).
    const int runs = testing::ScaledCases(3, 1);
    for (int run = 0; run < runs; ++run) {
      const sim::DispersedStart d =
          sim::DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion, sc.tsg, 1, run);
      ASSERT_TRUE(d.accepted);
      const State x0 = d.deputy_eci;
      ShadowPredictor predictor(pm, model, o, cert, &shadows);
      governor::HybridGovernor gov(model, predictor, o, &cert);
      sim::MissionOptions mo = sc.mission;
      mo.record_trajectory = false;
      const sim::MissionResult r = sim::RunMission(model, &gov, x0, mo);
      EXPECT_TRUE(r.success) << name << " run " << run;
    }
    for (const Shadow& s : shadows) {
      std::printf("%s, %s %s: %ld proposals compared, %ld other decisions, max |diff| %.3g s\n",
                  name, ToString(s.options.isa), ToString(s.options.precision), s.compared,
                  s.flipped, s.max_diff_s);
      EXPECT_GT(s.compared, 100) << name;
      // A decision flips only when the feasibility boundary lies between the two proposals:
      // never seen in double (2e-15 s apart); single stays within 1e-6 of the label range.
      if (s.options.precision == Precision::kDouble) {
        // Within the parity tolerance of a label range of at most one period.
        EXPECT_LT(s.max_diff_s, 1e-12 * model.period_s()) << name << " " << ToString(s.options.isa);
        EXPECT_EQ(s.flipped, 0) << name << " " << ToString(s.options.isa);
      } else {
        EXPECT_LT(s.max_diff_s, 1e-6 * model.period_s()) << name << " " << ToString(s.options.isa);
        EXPECT_LE(s.flipped, s.compared / 1000) << name << " " << ToString(s.options.isa);
      }
    }
  }
}

}  // namespace
}  // namespace ltsg::learn
