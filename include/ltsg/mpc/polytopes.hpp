// SPDX-License-Identifier: MIT
// Polyhedral inner approximations of the mission constraints (docs/peers.md): every polytope
// here lies inside the true constraint set, so a plan that meets them meets the exact ones.
#pragma once

#include <vector>

#include "ltsg/common/types.hpp"

namespace ltsg::mpc {

/// Inward unit normals n_f (n_f . p >= 0 inside) of the pyramid with `faces` faces inscribed in
/// the cone of half-angle `half_angle_rad` about the unit `axis`: its edges lie on the cone.
/// `reference` (not parallel to axis) places the first edge. Preconditions: faces >= 3,
/// 0 < half_angle_rad < pi/2.
std::vector<Vector3> InscribedPyramid(const Vector3& axis,
                                      const Vector3& reference,
                                      double half_angle_rad,
                                      int faces);

/// Half-width of the box |u_i| <= w inscribed in the ball |u| <= u_max: its corners lie
/// 1e-9 (relative) inside the sphere.
double ThrustBoxHalfWidth(double u_max_km_s2);

}  // namespace ltsg::mpc
