// SPDX-License-Identifier: MIT
#include "ltsg/control/gain_schedule.hpp"

#include <gtest/gtest.h>

#include "testing/fixtures.hpp"

namespace ltsg::control {
namespace {

TEST(GainSchedule, EveryNodeConvergedAndStabilizes) {
  for (const char* name : {"leo", "molniya"}) {
    const GainSchedule& g = testing::ShippedModel(name).gains();
    EXPECT_LT(g.summary().max_relative_residual, 1e-12) << name;
    EXPECT_LT(g.summary().max_spectral_radius, 1.0) << name;
    EXPECT_EQ(g.summary().nodes, g.size());
  }
}

TEST(GainSchedule, InterpolatesLinearlyBetweenNodesAndWraps) {
  const GainSchedule& g = testing::ShippedModel("molniya").gains();
  const GainMatrix mid = g.Interpolate({10, 0.25});
  EXPECT_LT((mid - (0.75 * g.NodeGain(10) + 0.25 * g.NodeGain(11))).norm(), 1e-15 * mid.norm());
  EXPECT_EQ(g.Interpolate({g.size() - 1, 1.0}), g.NodeGain(0));
}

TEST(GainSchedule, LeoGainBarelyVariesAlongTheOrbit) {
  // SPEC §3 prototype fact: ~1e-6 relative variation at dt = 1 s in LEO.
  const GainSchedule& g = testing::ShippedModel("leo").gains();
  double worst = 0.0;
  for (int i = 0; i < g.size(); i += 37)
    worst = std::max(worst, (g.NodeGain(i) - g.NodeGain(0)).norm());
  EXPECT_LT(worst / g.NodeGain(0).norm(), 1e-4);
}

TEST(GainSchedule, MolniyaGainVariesWithTheOrbit) {
  const GainSchedule& g = testing::ShippedModel("molniya").gains();
  double worst = 0.0;
  for (int i = 0; i < g.size(); i += 37)
    worst = std::max(worst, (g.NodeGain(i) - g.NodeGain(0)).norm());
  EXPECT_GT(worst / g.NodeGain(0).norm(), 1e-6);
}

}  // namespace
}  // namespace ltsg::control
