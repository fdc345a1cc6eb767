// SPDX-License-Identifier: MIT
// Earth oblateness (J2) for the fault plant (docs/robustness.md): the true Chief and Deputy feel
// it, the governor's Keplerian model does not.
#pragma once

#include "ltsg/astro/integrators.hpp"
#include "ltsg/astro/two_body.hpp"
#include "ltsg/common/types.hpp"

namespace ltsg::astro {

/// Earth's J2 and equatorial radius (EGM2008 / WGS-84).
inline constexpr double kEarthJ2 = 1.08262668e-3;
inline constexpr double kEarthRadius_km = 6378.137;

struct J2Gravity {
  double mu_km3_s2 = 398600.4418;
  double j2 = kEarthJ2;
  double radius_km = kEarthRadius_km;
};

/// Returns the two-body plus J2 acceleration (km/s^2), z along the Earth's polar axis.
/// Precondition: r != 0.
inline Vector3 J2Acceleration(const Vector3& r_km, const J2Gravity& g) {
  const double r2 = r_km.squaredNorm();
  const double z2_r2 = r_km.z() * r_km.z() / r2;
  // -(3/2) J2 mu R^2 / r^5 [x (1 - 5 z^2/r^2), y (1 - 5 z^2/r^2), z (3 - 5 z^2/r^2)]
  const double c =
      -1.5 * g.j2 * g.mu_km3_s2 * g.radius_km * g.radius_km / (r2 * r2 * std::sqrt(r2));
  const Vector3 pert(c * r_km.x() * (1.0 - 5.0 * z2_r2), c * r_km.y() * (1.0 - 5.0 * z2_r2),
                     c * r_km.z() * (3.0 - 5.0 * z2_r2));
  return TwoBodyAcceleration(r_km, g.mu_km3_s2) + pert;
}

/// Advances x over dt_s in `substeps` RK4 steps under J2 gravity and the held control u.
inline State PropagateZohJ2(
    const State& x, const Vector3& u_km_s2, double dt_s, int substeps, const J2Gravity& g) {
  const auto j2 = [&g](const Vector3& r) { return J2Acceleration(r, g); };
  State y = x;
  const double h = dt_s / substeps;
  for (int i = 0; i < substeps; ++i) y = Rk4StepIn(j2, y, u_km_s2, h);
  return y;
}

}  // namespace ltsg::astro
