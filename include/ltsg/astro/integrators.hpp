// SPDX-License-Identifier: MIT
// Fixed-step RK4 for the controlled two-body problem with a zero-order-hold control
// (SPEC §3). Inline: it is the inner loop of every closed-loop prediction.
#pragma once

#include "ltsg/astro/two_body.hpp"
#include "ltsg/common/types.hpp"

namespace ltsg::astro {

/// Most states one Rk4StepLanes call advances together.
inline constexpr int kMaxRk4Lanes = 8;

/// Advances the m states x[0..m) (1 <= m <= kMaxRk4Lanes) by one RK4 step of h_s, lane l under
/// the constant acceleration u[l] (km/s^2) and `gravity(r) -> km/s^2`. Each stage runs for
/// every lane before the next, so the lanes' independent dependency chains overlap in the
/// core; lane l's arithmetic is the one-lane step's, operation for operation (bit for bit).
/// Allocates nothing.
template <class Gravity>
inline void Rk4StepLanes(
    const Gravity& gravity, int m, State* x, const Vector3* u_km_s2, double h_s) {
  Vector3 a1[kMaxRk4Lanes], a2[kMaxRk4Lanes], a3[kMaxRk4Lanes];
  Vector3 r1[kMaxRk4Lanes], v1[kMaxRk4Lanes], r2[kMaxRk4Lanes], v2[kMaxRk4Lanes];
  Vector3 r3[kMaxRk4Lanes], v3[kMaxRk4Lanes];
  for (int l = 0; l < m; ++l) {
    a1[l] = gravity(x[l].head<3>()) + u_km_s2[l];
    r1[l] = x[l].head<3>() + (0.5 * h_s) * x[l].tail<3>();
    v1[l] = x[l].tail<3>() + (0.5 * h_s) * a1[l];
  }
  for (int l = 0; l < m; ++l) {
    a2[l] = gravity(r1[l]) + u_km_s2[l];
    r2[l] = x[l].head<3>() + (0.5 * h_s) * v1[l];
    v2[l] = x[l].tail<3>() + (0.5 * h_s) * a2[l];
  }
  for (int l = 0; l < m; ++l) {
    a3[l] = gravity(r2[l]) + u_km_s2[l];
    r3[l] = x[l].head<3>() + h_s * v2[l];
    v3[l] = x[l].tail<3>() + h_s * a3[l];
  }
  for (int l = 0; l < m; ++l) {
    const Vector3 a4 = gravity(r3[l]) + u_km_s2[l];
    const Vector3 r0 = x[l].head<3>();
    const Vector3 v0 = x[l].tail<3>();
    x[l].head<3>() = r0 + (h_s / 6.0) * (v0 + 2.0 * v1[l] + 2.0 * v2[l] + v3[l]);
    x[l].tail<3>() = v0 + (h_s / 6.0) * (a1[l] + 2.0 * a2[l] + 2.0 * a3[l] + a4);
  }
}

/// Advances x by one RK4 step of h_s under constant acceleration u (km/s^2) and the gravity
/// field `gravity(r) -> km/s^2`. Allocates nothing.
template <class Gravity>
inline State Rk4StepIn(const Gravity& gravity, const State& x, const Vector3& u_km_s2, double h_s) {
  State y = x;
  Rk4StepLanes(gravity, 1, &y, &u_km_s2, h_s);
  return y;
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

/// Advances the m states x[0..m) over dt_s in `substeps` equal RK4 steps, lane l under the held
/// control u[l] (km/s^2); lane l ends where PropagateZoh(x[l], u[l], ...) does, bit for bit.
inline void PropagateZohLanes(
    int m, State* x, const Vector3* u_km_s2, double dt_s, int substeps, double mu_km3_s2) {
  const auto two_body = [mu_km3_s2](const Vector3& r) { return TwoBodyAcceleration(r, mu_km3_s2); };
  const double h = dt_s / substeps;
  for (int i = 0; i < substeps; ++i) Rk4StepLanes(two_body, m, x, u_km_s2, h);
}

}  // namespace ltsg::astro
