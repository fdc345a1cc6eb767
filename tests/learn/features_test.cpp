// SPDX-License-Identifier: MIT
#include "ltsg/learn/features.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "learn/learn_fixtures.hpp"
#include "ltsg/astro/frames.hpp"
#include "ltsg/astro/orbital_elements.hpp"
#include "ltsg/learn/predictor_model.hpp"
#include "ltsg/learn/training_set.hpp"

namespace ltsg::learn {
namespace {

TEST(Features, NamesMatchCounts) {
  EXPECT_EQ(FeatureNames(FeatureSet::kRawEci).size(), 12u);
  EXPECT_EQ(FeatureNames(FeatureSet::kPhysics).size(), 9u);
  EXPECT_EQ(FeatureCount(FeatureSet::kRawEci), 12);
  EXPECT_EQ(FeatureCount(FeatureSet::kPhysics), 9);
  EXPECT_EQ(FeatureNames(FeatureSet::kOrbit).size(), 11u);
  EXPECT_EQ(FeatureCount(FeatureSet::kOrbit), 11);
  for (FeatureSet f : {FeatureSet::kRawEci, FeatureSet::kPhysics, FeatureSet::kOrbit}) {
    FeatureSet back = FeatureSet::kRawEci;
    ASSERT_TRUE(ParseFeatureSet(ToString(f), &back));
    EXPECT_EQ(back, f);
  }
}

// The orbit features read the orbit off the Chief's state: the same relative state on two
// orbits differs only in what the orbit scales (velocity over n, shift over P, ln P, e, nu).
TEST(Features, OrbitFeaturesAreScaledByTheChiefsOwnOrbit) {
  constexpr double kMu = 398600.4418;
  double x[kMaxFeatures], y[kMaxFeatures];
  astro::OrbitalElements low{6778.137, 0.001, 0.9, 0.2, 0.3, 1.1};
  astro::OrbitalElements high = low;
  high.a_km = 8378.137;
  const State cl = astro::ElementsToState(low, kMu), ch = astro::ElementsToState(high, kMu);
  const State d_rel = (State() << -10.0, 0.2, 0.1, 0.001, -0.002, 0.0005).finished();
  const auto deputy = [&](const State& c) {  // the Chief plus d_rel along its VNB axes
    const Matrix3 r = astro::VnbRotationFromEci(c);
    State d = c;
    d.head<3>() += r.transpose() * d_rel.head<3>();
    d.tail<3>() += r.transpose() * d_rel.tail<3>();
    return d;
  };
  const State dl = deputy(cl), dh = deputy(ch);
  const double pl = astro::OrbitalPeriod(low.a_km, kMu), ph = astro::OrbitalPeriod(high.a_km, kMu);
  ComputeFeatures(FeatureSet::kOrbit, 123.0, cl, dl, -0.25 * pl, 0.0, x, kMu);
  ComputeFeatures(FeatureSet::kOrbit, 123.0, ch, dh, -0.25 * ph, 0.0, y, kMu);
  const State rl = astro::RelativeStateVnb(cl, dl);
  const double nl = 2.0 * std::numbers::pi / pl;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(x[i], rl[i], 1e-9);
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(x[i], rl[i] / nl, 1e-6);
  EXPECT_NEAR(x[6], std::sin(1.1), 1e-9);
  EXPECT_NEAR(x[7], std::cos(1.1), 1e-9);
  EXPECT_NEAR(x[8], -0.25, 1e-12);  // a quarter orbit back on both orbits
  EXPECT_NEAR(y[8], -0.25, 1e-12);
  EXPECT_NEAR(x[9], std::log(pl / 3600.0), 1e-12);
  EXPECT_NEAR(y[9], std::log(ph / 3600.0), 1e-12);
  EXPECT_NEAR(x[10], 0.001, 1e-12);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(x[i], y[i], 1e-6);  // km stay km
  EXPECT_NEAR(LabelUnit(FeatureSet::kOrbit, ch, kMu), ph, 1e-6 * ph);
  EXPECT_EQ(LabelUnit(FeatureSet::kPhysics, ch, kMu), 1.0);
}

// A label in periods comes back as the same shift in seconds; in seconds (unit 1), exactly.
TEST(Features, LabelsInPeriodsDenormalizeToSeconds) {
  PhaseModel m;
  m.label = LabelKind::kIncrement;
  m.label_min_s = 0.0;
  m.label_max_s = 0.05;  // periods
  const double period = 6000.0, prev = -900.0, shift = -600.0;
  const double y = m.Normalize(m.Target(shift, prev, period));
  EXPECT_NEAR(m.Shift(y, prev, period), shift, 1e-9);
  m.label = LabelKind::kTBack;
  m.label_min_s = -1.0;
  m.label_max_s = 0.0;
  EXPECT_NEAR(m.Shift(m.Normalize(m.Target(shift, prev, period)), prev, period), shift, 1e-9);
  m.label_min_s = -6000.0;
  EXPECT_EQ(m.Shift(m.Normalize(m.Target(shift, prev)), prev), shift);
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
