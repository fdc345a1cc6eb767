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

TEST(Frames, LvlhIsARightHandedRotationWithXRadialAndZNormal) {
  const KeplerOrbit orbit({26646.680769, 0.74, 1.096067, 0.0, 4.88692, 5.9114}, kEarthMu_km3_s2);
  for (int i = 0; i < 50; ++i) {
    const State c = orbit.StateAt(i * 900.0);
    const Matrix3 R = LvlhRotationFromEci(c);
    EXPECT_LT((R * R.transpose() - Matrix3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    EXPECT_LT((R * Position(c) - Vector3(Position(c).norm(), 0, 0)).norm(), 1e-9);
    EXPECT_NEAR(R.row(2).dot(AngularMomentum(c).normalized()), 1.0, 1e-14);
    EXPECT_GT(R.row(1).dot(Velocity(c)), 0.0);  // y on the velocity's side
  }
}

// The relative velocity of both rotating frames is the time derivative of the relative position
// expressed in the frame (docs/units_and_frames.md), checked by central differences over a
// Molniya orbit and a Deputy on its own orbit.
TEST(Frames, RotatingVelocitiesAreTheDerivativeOfTheRelativePosition) {
  const KeplerOrbit chief({26646.680769, 0.74, 1.096067, 0.0, 4.88692, 5.9114}, kEarthMu_km3_s2);
  const KeplerOrbit deputy({26650.0, 0.7395, 1.0962, 0.0001, 4.8870, 5.9100}, kEarthMu_km3_s2);
  const double h = 0.05;  // s
  for (int i = 0; i < 40; ++i) {
    const double t = i * 1100.0;
    const auto vnb = [&](double s) {
      return ToRotatingVnb(chief.StateAt(s), deputy.StateAt(s), kEarthMu_km3_s2);
    };
    const auto lvlh = [&](double s) { return ToRotatingLvlh(chief.StateAt(s), deputy.StateAt(s)); };
    const Vector3 d_vnb = (vnb(t + h).head<3>() - vnb(t - h).head<3>()) / (2 * h);
    const Vector3 d_lvlh = (lvlh(t + h).head<3>() - lvlh(t - h).head<3>()) / (2 * h);
    const double scale = vnb(t).tail<3>().norm();
    EXPECT_LT((d_vnb - vnb(t).tail<3>()).norm(), 1e-6 * scale + 1e-9) << "t = " << t;
    EXPECT_LT((d_lvlh - lvlh(t).tail<3>()).norm(), 1e-6 * scale + 1e-9) << "t = " << t;
    EXPECT_NEAR(vnb(t).head<3>().norm(), lvlh(t).head<3>().norm(), 1e-9);
  }
}

TEST(Frames, RotatingFramesRoundTrip) {
  const KeplerOrbit orbit({6798.281637, 0.000551, 0.900516, 5.909781, 1.872335, 2.1555},
                          kEarthMu_km3_s2);
  const State c = orbit.StateAt(100.0);
  const State x = orbit.StateAt(95.0) + (State() << 0.3, -1.0, 0.2, 1e-4, 2e-4, -3e-4).finished();
  EXPECT_LT((FromRotatingLvlh(c, ToRotatingLvlh(c, x)) - x).norm(), 1e-9);
  EXPECT_LT((FromRotatingVnb(c, ToRotatingVnb(c, x, kEarthMu_km3_s2), kEarthMu_km3_s2) - x).norm(),
            1e-9);
  // 20 km behind, 1 km below on a circular-ish orbit: LVLH y = -20 is VNB x = -20 (nearly).
  const State rel = ToRotatingLvlh(
      c, FromRotatingVnb(c, (State() << -20, 0, -1, 0, 0, 0).finished(), kEarthMu_km3_s2));
  EXPECT_NEAR(rel[1], -20.0, 0.05);
  EXPECT_NEAR(rel[0], -1.0, 0.05);  // VNB z = v x n points up (radially out): z = -1 is below
}

}  // namespace
}  // namespace ltsg::astro
