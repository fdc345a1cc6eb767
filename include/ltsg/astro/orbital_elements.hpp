// SPDX-License-Identifier: MIT
// Classical orbital elements and their conversion to and from Cartesian ECI state.
#pragma once

#include "ltsg/common/types.hpp"

namespace ltsg::astro {

/// Classical elements of an elliptic orbit (angles in rad).
struct OrbitalElements {
  double a_km = 0.0;      ///< semi-major axis, > 0
  double e = 0.0;         ///< eccentricity, [0, 1)
  double i_rad = 0.0;     ///< inclination, [0, pi]
  double raan_rad = 0.0;  ///< right ascension of the ascending node
  double argp_rad = 0.0;  ///< argument of periapsis
  double nu_rad = 0.0;    ///< true anomaly
};

/// Returns the ECI state of the elements. Throws std::invalid_argument unless 0 <= e < 1, a > 0.
State ElementsToState(const OrbitalElements& elements, double mu_km3_s2);

/// Returns the elements of an elliptic ECI state. Singular cases follow the usual convention:
/// equatorial orbits (i < 1e-11 rad) take raan = 0; circular ones (e < 1e-11) take argp = 0 and
/// measure nu from the node (or from x if also equatorial). Angles are in [0, 2 pi).
/// Throws std::invalid_argument for a non-finite or non-elliptic state.
OrbitalElements StateToElements(const State& x_eci, double mu_km3_s2);

/// Anomaly conversions for 0 <= e < 1 (rad).
double TrueToEccentricAnomaly(double nu_rad, double e);
double EccentricToTrueAnomaly(double ecc_rad, double e);
double EccentricToMeanAnomaly(double ecc_rad, double e);

/// Returns the orbital period 2 pi sqrt(a^3 / mu) (s).
double OrbitalPeriod(double a_km, double mu_km3_s2);

}  // namespace ltsg::astro
