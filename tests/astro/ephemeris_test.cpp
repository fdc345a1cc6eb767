// SPDX-License-Identifier: MIT
#include "ltsg/astro/ephemeris.hpp"

#include <gtest/gtest.h>

#include "ltsg/astro/constants.hpp"
#include "ltsg/common/random.hpp"

namespace ltsg::astro {
namespace {

// Cubic Hermite error ~ h^4 n^4 r / 384 ~ 1e-10 km at h = 1 s (LEO, Molniya perigee);
// bounds leave a factor ~10 for the velocity term and rounding.
constexpr double kPositionTol_km = 1e-9;
constexpr double kVelocityTol_km_s = 1e-11;

void ExpectTableMatchesKepler(const OrbitalElements& el) {
  const KeplerOrbit orbit(el, kEarthMu_km3_s2);
  const ChiefEphemeris eph(orbit, 1.0);
  Random rng(3, 1);
  double worst_r = 0.0, worst_v = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double t = (rng.Uniform() * 4.0 - 2.0) * orbit.period_s();  // both signs, wraps
    const State d = eph.StateAt(t) - orbit.StateAt(t);
    worst_r = std::max(worst_r, d.head<3>().norm());
    worst_v = std::max(worst_v, d.tail<3>().norm());
  }
  EXPECT_LT(worst_r, kPositionTol_km);
  EXPECT_LT(worst_v, kVelocityTol_km_s);
}

TEST(ChiefEphemeris, InterpolationMatchesKeplerInLeo) {
  ExpectTableMatchesKepler({6798.281637, 0.000551, 0.900516, 5.909781, 1.872335, 2.1555});
}

TEST(ChiefEphemeris, InterpolationMatchesKeplerThroughMolniyaPerigee) {
  ExpectTableMatchesKepler({26646.680769, 0.74, 1.096067, 0.0, 4.88692, 5.9114});
}

TEST(ChiefEphemeris, NodesAreExactAndTheTableIsPeriodic) {
  const KeplerOrbit orbit({7000.0, 0.1, 0.5, 0.1, 0.2, 0.3}, kEarthMu_km3_s2);
  const ChiefEphemeris eph(orbit, 2.0);
  EXPECT_LE(eph.step_s(), 2.0);
  EXPECT_NEAR(eph.step_s() * eph.size(), orbit.period_s(), 1e-9);
  for (int i : {0, 1, 17, eph.size() - 1}) {
    EXPECT_EQ(eph.NodeState(i), orbit.StateAt(i * eph.step_s())) << i;  // stored exactly
    // Looking a node up by time rounds i * h; the result is the node to rounding.
    EXPECT_LT((eph.StateAt(i * eph.step_s()) - eph.NodeState(i)).norm(), 1e-11) << i;
  }
  EXPECT_LT((eph.StateAt(-1.0) - eph.StateAt(orbit.period_s() - 1.0)).norm(), 1e-9);
}

}  // namespace
}  // namespace ltsg::astro
