// SPDX-License-Identifier: MIT
#include "ltsg/astro/integrators.hpp"

#include <gtest/gtest.h>

#include "ltsg/astro/constants.hpp"
#include "ltsg/astro/kepler.hpp"

namespace ltsg::astro {
namespace {

TEST(Integrators, ZohControlIsExactInFreeSpace) {
  // mu = 0: constant acceleration, RK4 is exact for a quadratic trajectory.
  State x;
  x << 1, 2, 3, 0.1, -0.2, 0.3;
  const Vector3 u(1e-4, -2e-4, 3e-4);
  const State y = PropagateZoh(x, u, 10.0, 3, 0.0);
  const Vector3 r = Position(x) + 10.0 * Velocity(x) + 0.5 * 100.0 * u;
  EXPECT_LT((Position(y) - r).norm(), 1e-13);
  EXPECT_LT((Velocity(y) - (Velocity(x) + 10.0 * u)).norm(), 1e-15);
}

TEST(Integrators, Rk4IsFourthOrder) {
  const KeplerOrbit orbit({6798.28, 0.1, 0.9, 0.1, 0.2, 0.0}, kEarthMu_km3_s2);
  const double T = 600.0;
  auto error = [&](double h) {
    State x = orbit.StateAt(0.0);
    const int n = static_cast<int>(std::lround(T / h));
    for (int k = 0; k < n; ++k) x = Rk4Step(x, Vector3::Zero(), h, kEarthMu_km3_s2);
    return (Position(x) - Position(orbit.StateAt(T))).norm();
  };
  const double ratio = error(20.0) / error(10.0);
  EXPECT_GT(ratio, 14.0);  // 2^4 = 16 for a fourth-order method
  EXPECT_LT(ratio, 18.0);
}

}  // namespace
}  // namespace ltsg::astro
