// SPDX-License-Identifier: MIT
#include "ltsg/mpc/polytopes.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "ltsg/common/check.hpp"

namespace ltsg::mpc {

std::vector<Vector3> InscribedPyramid(const Vector3& axis,
                                      const Vector3& reference,
                                      double half_angle_rad,
                                      int faces) {
  LTSG_CHECK_ARG(faces >= 3, "the pyramid needs at least 3 faces");
  LTSG_CHECK_ARG(half_angle_rad > 0.0 && half_angle_rad < 0.5 * std::numbers::pi,
                 "the pyramid's half-angle must lie in (0, 90) deg");
  const Vector3 d = axis.normalized();
  Vector3 e1 = reference - reference.dot(d) * d;
  LTSG_CHECK_ARG(e1.norm() > 1e-12 * reference.norm(), "reference is parallel to the axis");
  e1.normalize();
  const Vector3 e2 = d.cross(e1);
  const double c = std::cos(half_angle_rad);
  const double s = std::sin(half_angle_rad);
  auto edge = [&](int f) {
    const double th = 2.0 * std::numbers::pi * f / faces;
    return Vector3(c * d + s * (std::cos(th) * e1 + std::sin(th) * e2));
  };
  std::vector<Vector3> normals;
  normals.reserve(static_cast<std::size_t>(faces));
  for (int f = 0; f < faces; ++f) {
    Vector3 n = edge(f).cross(edge(f + 1)).normalized();
    if (n.dot(d) < 0.0) n = -n;  // inward: the axis is inside
    normals.push_back(n);
  }
  return normals;
}

double ThrustBoxHalfWidth(double u_max_km_s2) {
  return u_max_km_s2 * (1.0 - 1e-9) / std::sqrt(3.0);
}

}  // namespace ltsg::mpc
