// SPDX-License-Identifier: MIT
#include "ltsg/astro/orbital_elements.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ltsg/astro/constants.hpp"
#include "ltsg/common/random.hpp"

namespace ltsg::astro {
namespace {

// Round trips lose a few ulps of the state (1e4 km) per conversion.
constexpr double kStateRoundTripTol = 1e-8;
constexpr double kAngleTol_rad = 1e-9;

double AngleDiff(double a, double b) { return std::remainder(a - b, kTwoPi); }

TEST(OrbitalElements, StateRoundTripsThroughElementsForRandomOrbits) {
  Random rng(7, 0);
  for (int i = 0; i < 500; ++i) {
    OrbitalElements el;
    el.a_km = 6600.0 + 40000.0 * rng.Uniform();
    el.e = 0.95 * rng.Uniform();
    el.i_rad = 0.01 + 3.1 * rng.Uniform();
    el.raan_rad = kTwoPi * rng.Uniform();
    el.argp_rad = kTwoPi * rng.Uniform();
    el.nu_rad = kTwoPi * rng.Uniform();
    const State x = ElementsToState(el, kEarthMu_km3_s2);
    const OrbitalElements back = StateToElements(x, kEarthMu_km3_s2);
    EXPECT_NEAR(back.a_km, el.a_km, 1e-8 * el.a_km);
    EXPECT_NEAR(back.e, el.e, 1e-10);
    EXPECT_NEAR(back.i_rad, el.i_rad, kAngleTol_rad);
    EXPECT_NEAR(AngleDiff(back.raan_rad, el.raan_rad), 0.0, kAngleTol_rad);
    const State again = ElementsToState(back, kEarthMu_km3_s2);
    EXPECT_LT((again - x).norm(), kStateRoundTripTol * x.norm());
  }
}

TEST(OrbitalElements, PaperOrbitsRoundTrip) {
  const OrbitalElements leo{6798.281637, 0.000551, 0.900516, 5.909781, 1.872335, 2.1555};
  const OrbitalElements mol{26646.680769, 0.74, 1.096067, 0.0, 4.88692, 5.9114};
  for (const auto& el : {leo, mol}) {
    const OrbitalElements back =
        StateToElements(ElementsToState(el, kEarthMu_km3_s2), kEarthMu_km3_s2);
    EXPECT_NEAR(AngleDiff(back.argp_rad, el.argp_rad), 0.0, 1e-7);
    EXPECT_NEAR(AngleDiff(back.nu_rad, el.nu_rad), 0.0, 1e-7);
  }
}

TEST(OrbitalElements, CircularEquatorialOrbitUsesTheConvention) {
  const OrbitalElements el{7000.0, 0.0, 0.0, 0.0, 0.0, 1.0};
  const OrbitalElements back =
      StateToElements(ElementsToState(el, kEarthMu_km3_s2), kEarthMu_km3_s2);
  EXPECT_EQ(back.e, 0.0);
  EXPECT_EQ(back.raan_rad, 0.0);
  EXPECT_EQ(back.argp_rad, 0.0);
  EXPECT_NEAR(back.nu_rad, 1.0, kAngleTol_rad);
}

TEST(OrbitalElements, AnomalyConversionsAreInverse) {
  for (double e : {0.0, 0.3, 0.74, 0.95}) {
    for (double nu = -3.0; nu <= 3.0; nu += 0.25) {
      EXPECT_NEAR(EccentricToTrueAnomaly(TrueToEccentricAnomaly(nu, e), e), nu, 1e-12);
    }
  }
}

TEST(OrbitalElements, RejectsHyperbolicAndNonFiniteStates) {
  State x;
  x << 7000, 0, 0, 0, 20, 0;  // far above escape speed
  EXPECT_THROW(StateToElements(x, kEarthMu_km3_s2), std::invalid_argument);
  x << 7000, 0, 0, 0, std::nan(""), 0;
  EXPECT_THROW(StateToElements(x, kEarthMu_km3_s2), std::invalid_argument);
}

}  // namespace
}  // namespace ltsg::astro
