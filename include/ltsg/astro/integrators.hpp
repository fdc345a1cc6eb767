// SPDX-License-Identifier: MIT
// Fixed-step RK4 for the controlled two-body problem with a zero-order-hold control
// (SPEC §3). Inline: it is the inner loop of every closed-loop prediction.
#pragma once

#include "ltsg/astro/two_body.hpp"
#include "ltsg/common/types.hpp"

namespace ltsg::astro {

/// Advances x by one RK4 step of h_s under constant acceleration u (km/s^2) and the gravity
/// field `gravity(r) -> km/s^2`. Allocates nothing.
template <class Gravity>
inline State Rk4StepIn(const Gravity& gravity, const State& x, const Vector3& u_km_s2, double h_s) {
  const auto r0 = x.head<3>();
  const auto v0 = x.tail<3>();
  const Vector3 a1 = gravity(r0) + u_km_s2;
  const Vector3 r1 = r0 + (0.5 * h_s) * v0;
  const Vector3 v1 = v0 + (0.5 * h_s) * a1;
  const Vector3 a2 = gravity(r1) + u_km_s2;
  const Vector3 r2 = r0 + (0.5 * h_s) * v1;
  const Vector3 v2 = v0 + (0.5 * h_s) * a2;
  const Vector3 a3 = gravity(r2) + u_km_s2;
  const Vector3 r3 = r0 + h_s * v2;
  const Vector3 v3 = v0 + h_s * a3;
  const Vector3 a4 = gravity(r3) + u_km_s2;
  State out;
  out.head<3>() = r0 + (h_s / 6.0) * (v0 + 2.0 * v1 + 2.0 * v2 + v3);
  out.tail<3>() = v0 + (h_s / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  return out;
}

/// Advances x by one RK4 step of h_s under two-body gravity and constant acceleration u.
inline State Rk4Step(const State& x, const Vector3& u_km_s2, double h_s, double mu_km3_s2) {
  const auto two_body = [mu_km3_s2](const Vector3& r) { return TwoBodyAcceleration(r, mu_km3_s2); };
  return Rk4StepIn(two_body, x, u_km_s2, h_s);
}

/// Advances x over dt_s in `substeps` equal RK4 steps under the held control u (km/s^2).
inline State PropagateZoh(
    const State& x, const Vector3& u_km_s2, double dt_s, int substeps, double mu_km3_s2) {
  State y = x;
  const double h = dt_s / substeps;
  for (int i = 0; i < substeps; ++i) y = Rk4Step(y, u_km_s2, h, mu_km3_s2);
  return y;
}

}  // namespace ltsg::astro
