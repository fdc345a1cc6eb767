// SPDX-License-Identifier: MIT
#include "ltsg/learn/features.hpp"

#include <gtest/gtest.h>

#include "learn/learn_fixtures.hpp"
#include "ltsg/astro/frames.hpp"
#include "ltsg/learn/training_set.hpp"

namespace ltsg::learn {
namespace {

TEST(Features, NamesMatchCounts) {
  EXPECT_EQ(FeatureNames(FeatureSet::kRawEci).size(), 12u);
  EXPECT_EQ(FeatureNames(FeatureSet::kPhysics).size(), 9u);
  EXPECT_EQ(FeatureCount(FeatureSet::kRawEci), 12);
  EXPECT_EQ(FeatureCount(FeatureSet::kPhysics), 9);
}

TEST(Features, PhysicsFeaturesAreTheVnbRelativeStatePhaseAndPreviousShift) {
  const State c = testing::ShippedModel("leo").ChiefAt(100);
  const State d = testing::NominalDeputy("leo");
  double x[kMaxFeatures];
  const double period = testing::ShippedModel("leo").period_s();
  ComputeFeatures(FeatureSet::kPhysics, 100.0, c, d, -42.0, period, x);
  const State rel = astro::RelativeStateVnb(c, d);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(x[i], rel[i]);
  EXPECT_NEAR(x[6] * x[6] + x[7] * x[7], 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(x[8], -42.0 / period);
  ComputeFeatures(FeatureSet::kRawEci, 100.0, c, d, -42.0, period, x);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(x[i], c[i]);
    EXPECT_EQ(x[6 + i], d[i]);
  }
}

TEST(PhaseLayout, SelectsByFirstUpdateAndDistance) {
  PhaseLayout leo{{{PhaseKind::kInitial, 1}, {PhaseKind::kFar, 2}, {PhaseKind::kNear, 3}}, 1.0};
  EXPECT_EQ(leo.Select(true, 50.0), 0);
  EXPECT_EQ(leo.Select(false, 1.5), 1);
  EXPECT_EQ(leo.Select(false, 1.0), 2);
  PhaseLayout molniya{{{PhaseKind::kFar, 100}, {PhaseKind::kNear, 100}}, 1.0};
  EXPECT_EQ(molniya.Select(true, 50.0), 0);  // no initial model: far/near by distance
  EXPECT_EQ(molniya.Select(false, 0.5), 1);
}

TEST(TrainingSet, WindowsStayInsideTheirTrajectoryAndMatchTheLayout) {
  const TrajectoryTable t = testing::SmallLeoTable(FeatureSet::kPhysics, 6);
  const PhaseLayout& layout = testing::ShippedScenario("leo").phases;
  std::vector<int> all(t.trajectories());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  std::size_t total = 0;
  for (int p = 0; p < static_cast<int>(layout.phases.size()); ++p) {
    const int w = layout.phases[static_cast<std::size_t>(p)].window;
    const auto ends = PhaseWindows(t, layout, p, all);
    total += ends.size();
    for (std::int64_t j : ends) {
      const auto tr = std::upper_bound(t.offset.begin(), t.offset.end(), j) - t.offset.begin() - 1;
      EXPECT_GE(j - w + 1, t.offset[static_cast<std::size_t>(tr)])
          << "window leaves its trajectory";
    }
  }
  EXPECT_EQ(PhaseWindows(t, layout, 0, all).size(),
            t.trajectories());  // one initial per trajectory
  EXPECT_LE(total, t.samples());
  EXPECT_GE(total + t.trajectories() * 2, t.samples());  // only windows that do not fit are lost
  // The previous shift of a sample is the label before it, -period at the first.
  EXPECT_EQ(t.t_back_prev_s[0], -t.period_s);
  EXPECT_EQ(t.t_back_prev_s[1], t.t_back_s[0]);
}

TEST(TrainingSet, FoldsAreGroupedBalancedAndSeeded) {
  std::vector<int> trajs(23);
  for (int i = 0; i < 23; ++i) trajs[static_cast<std::size_t>(i)] = 2 * i;
  const auto f = AssignFolds(trajs, 5, 3);
  std::vector<int> count(5, 0);
  for (int x : f) ++count[static_cast<std::size_t>(x)];
  for (int c : count) EXPECT_TRUE(c == 4 || c == 5);
  EXPECT_EQ(f, AssignFolds(trajs, 5, 3));
  EXPECT_NE(f, AssignFolds(trajs, 5, 4));
  EXPECT_THROW(AssignFolds(trajs, 1, 3), std::invalid_argument);
}

}  // namespace
}  // namespace ltsg::learn
