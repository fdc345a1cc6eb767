// SPDX-License-Identifier: MIT
#include "ltsg/astro/frames.hpp"

#include <gtest/gtest.h>

#include "ltsg/astro/constants.hpp"
#include "ltsg/astro/kepler.hpp"
#include "ltsg/astro/two_body.hpp"

namespace ltsg::astro {
namespace {

TEST(Frames, VnbIsARightHandedRotationWithXAlongVelocity) {
  const KeplerOrbit orbit({26646.680769, 0.74, 1.096067, 0.0, 4.88692, 5.9114}, kEarthMu_km3_s2);
  for (int i = 0; i < 50; ++i) {
    const State c = orbit.StateAt(i * 900.0);
    const Matrix3 vnb_R_eci = VnbRotationFromEci(c);
    EXPECT_LT((vnb_R_eci * vnb_R_eci.transpose() - Matrix3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(vnb_R_eci.determinant(), 1.0, 1e-14);
    EXPECT_LT((vnb_R_eci * Velocity(c) - Vector3(Velocity(c).norm(), 0, 0)).norm(), 1e-12);
    // y is the orbit normal direction of r x v.
    EXPECT_NEAR(vnb_R_eci.row(1).dot(AngularMomentum(c).normalized()), 1.0, 1e-14);
  }
}

TEST(Frames, RelativeStateBehindTheChiefHasNegativeX) {
  const KeplerOrbit orbit({6798.281637, 0.000551, 0.900516, 5.909781, 1.872335, 2.1555},
                          kEarthMu_km3_s2);
  const State rel = RelativeStateVnb(orbit.StateAt(0.0), orbit.StateAt(-5.0));
  EXPECT_LT(rel[0], -30.0);           // ~5 s x 7.66 km/s behind
  EXPECT_LT(std::abs(rel[1]), 1e-9);  // same orbit plane
}

}  // namespace
}  // namespace ltsg::astro
