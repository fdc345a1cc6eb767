// SPDX-License-Identifier: MIT
// Thrust saturation (paper eq. 8): u := min(|u|, u_max) u / |u|. Enforces h2 by construction.
#pragma once

#include <cmath>

#include "ltsg/common/types.hpp"

namespace ltsg::control {

/// Returns u scaled onto the ball of radius u_max_km_s2 when it lies outside. Direction-keeping.
/// Writes whether it was outside when `saturated` is non-null.
inline Vector3 Saturate(const Vector3& u_km_s2, double u_max_km_s2, bool* saturated = nullptr) {
  const double n2 = u_km_s2.squaredNorm();
  const bool outside = n2 > u_max_km_s2 * u_max_km_s2;
  if (saturated != nullptr) *saturated = outside;
  if (!outside) return u_km_s2;
  return (u_max_km_s2 / std::sqrt(n2)) * u_km_s2;
}

}  // namespace ltsg::control
