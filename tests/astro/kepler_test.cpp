// SPDX-License-Identifier: MIT
#include "ltsg/astro/kepler.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ltsg/astro/constants.hpp"
#include "ltsg/astro/integrators.hpp"
#include "ltsg/astro/two_body.hpp"

namespace ltsg::astro {
namespace {

// Kepler residual: a few ulps of 2 pi (the solver's own stopping rule plus sin/cos rounding).
constexpr double kKeplerResidualTol = 1e-14;
// RK4 at 0.5 s over one period: global error ~ C h^4; measured ~1e-7 km (LEO) and
// ~3e-5 km (Molniya, through perigee); the bounds leave a factor ~3.
constexpr double kRk4LeoPositionTol_km = 5e-7;
constexpr double kRk4MolniyaPositionTol_km = 1e-4;
// Exact Kepler states conserve energy and momentum to rounding of ~1e4 km values.
constexpr double kConservationRelTol = 1e-13;

const OrbitalElements kLeo{6798.281637, 0.000551, 0.900516, 5.909781, 1.872335, 2.1555};
const OrbitalElements kMolniya{26646.680769, 0.74, 1.096067, 0.0, 4.88692, 5.9114};

TEST(Kepler, SolverSatisfiesKeplersEquationForEveryEccentricity) {
  for (double e : {0.0, 1e-6, 0.1, 0.5, 0.74, 0.9, 0.95, 0.99}) {
    for (int i = -50; i <= 50; ++i) {
      const double m = i * 0.1377;  // spans several turns, both signs
      const double ecc = SolveKeplerElliptic(m, e);
      EXPECT_NEAR(ecc - e * std::sin(ecc), m, kKeplerResidualTol * std::max(1.0, std::abs(m)))
          << "e = " << e << ", M = " << m;
    }
  }
}

TEST(Kepler, SolverRejectsHyperbolicEccentricityAndNaN) {
  EXPECT_THROW(SolveKeplerElliptic(1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(SolveKeplerElliptic(1.0, -0.1), std::invalid_argument);
  EXPECT_THROW(SolveKeplerElliptic(std::nan(""), 0.5), std::invalid_argument);
}

TEST(Kepler, OrbitReturnsToItsStartAfterOnePeriod) {
  for (const auto& el : {kLeo, kMolniya}) {
    const KeplerOrbit orbit(el, kEarthMu_km3_s2);
    const State a = orbit.StateAt(0.0);
    const State b = orbit.StateAt(orbit.period_s());
    EXPECT_LT((a - b).head<3>().norm(), 1e-8);
  }
}

TEST(Kepler, OrbitAtEpochMatchesTheElements) {
  const KeplerOrbit orbit(kMolniya, kEarthMu_km3_s2);
  EXPECT_LT((orbit.StateAt(0.0) - ElementsToState(kMolniya, kEarthMu_km3_s2)).norm(), 1e-9);
}

void ExpectRk4MatchesKepler(const OrbitalElements& el, double tol_km) {
  const KeplerOrbit orbit(el, kEarthMu_km3_s2);
  const double h = 0.5;
  const int n = static_cast<int>(std::ceil(orbit.period_s() / h));
  State x = orbit.StateAt(0.0);
  double worst = 0.0;
  for (int k = 1; k <= n; ++k) {
    x = Rk4Step(x, Vector3::Zero(), h, kEarthMu_km3_s2);
    worst = std::max(worst, (Position(x) - Position(orbit.StateAt(k * h))).norm());
  }
  EXPECT_LT(worst, tol_km);
}

TEST(Kepler, Rk4IntegrationAgreesWithKeplerOverOneLeoPeriod) {
  ExpectRk4MatchesKepler(kLeo, kRk4LeoPositionTol_km);
}

TEST(Kepler, Rk4IntegrationAgreesWithKeplerOverOneMolniyaPeriod) {
  ExpectRk4MatchesKepler(kMolniya, kRk4MolniyaPositionTol_km);
}

TEST(Kepler, StatesConserveEnergyAndAngularMomentum) {
  for (const auto& el : {kLeo, kMolniya}) {
    const KeplerOrbit orbit(el, kEarthMu_km3_s2);
    const State x0 = orbit.StateAt(0.0);
    const double e0 = SpecificEnergy(x0, kEarthMu_km3_s2);
    const Vector3 h0 = AngularMomentum(x0);
    for (int i = 1; i <= 97; ++i) {
      const State x = orbit.StateAt(i * orbit.period_s() / 97.3);
      EXPECT_NEAR(SpecificEnergy(x, kEarthMu_km3_s2), e0, kConservationRelTol * std::abs(e0) * 10);
      EXPECT_LT((AngularMomentum(x) - h0).norm(), kConservationRelTol * h0.norm() * 10);
    }
  }
}

}  // namespace
}  // namespace ltsg::astro
