// SPDX-License-Identifier: MIT
// Earth oblateness (J2) for the fault plant (issue #5): the true Chief and Deputy feel it, the
// governor's Keplerian model does not.
#pragma once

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
  State y = x;
  const double h = dt_s / substeps;
  for (int i = 0; i < substeps; ++i) {
    const auto r0 = y.head<3>();
    const auto v0 = y.tail<3>();
    const Vector3 a1 = J2Acceleration(r0, g) + u_km_s2;
    const Vector3 r1 = r0 + (0.5 * h) * v0;
    const Vector3 v1 = v0 + (0.5 * h) * a1;
    const Vector3 a2 = J2Acceleration(r1, g) + u_km_s2;
    const Vector3 r2 = r0 + (0.5 * h) * v1;
    const Vector3 v2 = v0 + (0.5 * h) * a2;
    const Vector3 a3 = J2Acceleration(r2, g) + u_km_s2;
    const Vector3 r3 = r0 + h * v2;
    const Vector3 v3 = v0 + h * a3;
    const Vector3 a4 = J2Acceleration(r3, g) + u_km_s2;
    State out;
    out.head<3>() = r0 + (h / 6.0) * (v0 + 2.0 * v1 + 2.0 * v2 + v3);
    out.tail<3>() = v0 + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    y = out;
  }
  return y;
}

}  // namespace ltsg::astro
