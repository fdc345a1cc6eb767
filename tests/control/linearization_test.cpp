// SPDX-License-Identifier: MIT
#include "ltsg/control/linearization.hpp"

#include <gtest/gtest.h>

#include "ltsg/astro/constants.hpp"
#include "ltsg/astro/two_body.hpp"

namespace ltsg::control {
namespace {

// Central differences with h = 1e-3 km: truncation ~h^2 |d3a| ~ 1e-18, rounding ~1e-16/1e-3.
constexpr double kFiniteDifferenceTol = 1e-12;

TEST(Linearization, GravityGradientMatchesCentralDifferences) {
  const Vector3 r(-5223.5, -1450.7, -4105.7);
  const ContinuousSystem sys = LinearizeTwoBody(r, astro::kEarthMu_km3_s2);
  const double h = 1e-3;
  for (int j = 0; j < 3; ++j) {
    Vector3 dr = Vector3::Zero();
    dr[j] = h;
    const Vector3 fd = (astro::TwoBodyAcceleration(r + dr, astro::kEarthMu_km3_s2) -
                        astro::TwoBodyAcceleration(r - dr, astro::kEarthMu_km3_s2)) /
                       (2 * h);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(sys.A(3 + i, j), fd[i], kFiniteDifferenceTol);
  }
  EXPECT_TRUE((sys.A.topRightCorner<3, 3>().isIdentity(0.0)));
  EXPECT_TRUE((sys.B.bottomRows<3>().isIdentity(0.0)));
  EXPECT_TRUE((sys.B.topRows<3>().isZero()));
}

}  // namespace
}  // namespace ltsg::control
