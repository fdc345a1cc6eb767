// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include "learn/learn_fixtures.hpp"
#include "ltsg/learn/network_predictor.hpp"

namespace ltsg::learn {
namespace {

NetWeights Random(int f, int h, unsigned seed) {
  return testing::RandomNetWeights(f, h, seed, 0.4, 3.0);
}

PredictorModel Model(const PhaseLayout& layout, double period) {
  PredictorModel m;
  m.period_s = period;
  m.near_distance_km = layout.near_distance_km;
  unsigned seed = 1;
  for (const PhaseSpec& s : layout.phases) {
    PhaseModel p;
    p.spec = s;
    p.label_min_s = -200.0;
    p.label_max_s = 0.0;
    p.weights = Random(FeatureCount(m.features), 5, seed++);
    m.phases.push_back(p);
  }
  return m;
}

TEST(NetworkPredictor, RuntimeWindowsEqualTheTrainingWindowsBitForBit) {
  // The governor builds features online; training built them from the dataset. They must agree,
  // or the network sees inputs it was never trained on.
  const TrajectoryTable t = testing::SmallLeoTable(FeatureSet::kPhysics, 4);
  const PhaseLayout& layout = testing::ShippedScenario("leo").phases;
  const PredictorModel m = Model(layout, t.period_s);
  NetworkPredictor p(m);
  std::vector<EigenNet> nets;
  for (const auto& ph : m.phases) nets.emplace_back(ph.weights);
  int compared = 0;
  for (std::size_t tr = 0; tr < t.trajectories(); ++tr) {
    p.Reset();
    for (std::int64_t j = t.offset[tr]; j < t.offset[tr + 1]; ++j) {
      const std::size_t s = static_cast<std::size_t>(j);
      p.Observe(t.time_s[s], t.chief_eci[s], t.deputy_eci[s], t.t_back_prev_s[s]);
      const governor::ShiftPrediction got = p.Predict();
      const int phase = layout.Select(j == t.offset[tr], t.distance_km[s]);
      const int w = layout.phases[static_cast<std::size_t>(phase)].window;
      if (j - t.offset[tr] + 1 < w) {
        EXPECT_FALSE(got.available);
        continue;
      }
      ASSERT_TRUE(got.available);
      EXPECT_EQ(got.phase, phase);
      const double y = nets[static_cast<std::size_t>(phase)].Forward(
          t.x.data() + (j - w + 1) * t.feature_count, w);
      EXPECT_EQ(got.t_back_s, m.phases[static_cast<std::size_t>(phase)].Denormalize(y));
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(NetworkPredictor, HoldsUntilTheWindowIsFull) {
  const PhaseLayout layout{{{PhaseKind::kFar, 100}, {PhaseKind::kNear, 100}}, 1.0};
  NetworkPredictor p(Model(layout, 5000.0));
  const State c = testing::ShippedModel("leo").ChiefAt(0);
  const State d = testing::NominalDeputy("leo");
  for (int k = 0; k < 99; ++k) {
    p.Observe(k, c, d, -10.0);
    EXPECT_FALSE(p.Predict().available) << k;
  }
  p.Observe(99, c, d, -10.0);
  EXPECT_TRUE(p.Predict().available);
  p.Reset();
  p.Observe(0, c, d, -10.0);
  EXPECT_FALSE(p.Predict().available);
}

TEST(NetworkPredictor, RefusesWeightsOfAnotherFeatureSet) {
  PredictorModel m = Model({{{PhaseKind::kFar, 2}, {PhaseKind::kNear, 3}}, 1.0}, 5000.0);
  m.phases[1].weights = Random(12, 5, 9);
  EXPECT_THROW(NetworkPredictor{m}, std::invalid_argument);
}

}  // namespace
}  // namespace ltsg::learn
