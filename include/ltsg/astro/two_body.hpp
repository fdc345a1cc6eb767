// SPDX-License-Identifier: MIT
// Two-body point-mass gravity and its gradient (paper eq. 3).
#pragma once

#include <cmath>

#include "ltsg/common/types.hpp"

namespace ltsg::astro {

/// Returns -mu r / |r|^3 (km/s^2). Precondition: r != 0.
inline Vector3 TwoBodyAcceleration(const Vector3& r_km, double mu_km3_s2) {
  const double r2 = r_km.squaredNorm();
  const double inv_r3 = 1.0 / (r2 * std::sqrt(r2));
  return (-mu_km3_s2 * inv_r3) * r_km;
}

/// Returns d(acceleration)/dr = mu/r^3 (3 r r^T / r^2 - I) (1/s^2).
Matrix3 GravityGradient(const Vector3& r_km, double mu_km3_s2);

/// Returns the specific orbital energy v^2/2 - mu/r (km^2/s^2).
double SpecificEnergy(const State& x, double mu_km3_s2);

/// Returns the specific angular momentum r x v (km^2/s).
inline Vector3 AngularMomentum(const State& x) { return Position(x).cross(Velocity(x)); }

}  // namespace ltsg::astro
