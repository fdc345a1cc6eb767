// SPDX-License-Identifier: MIT
#include "ltsg/astro/two_body.hpp"

namespace ltsg::astro {

Matrix3 GravityGradient(const Vector3& r_km, double mu_km3_s2) {
  const double r2 = r_km.squaredNorm();
  const double r = std::sqrt(r2);
  const double k = mu_km3_s2 / (r2 * r);
  return k * (3.0 * r_km * r_km.transpose() / r2 - Matrix3::Identity());
}

double SpecificEnergy(const State& x, double mu_km3_s2) {
  return 0.5 * Velocity(x).squaredNorm() - mu_km3_s2 / Position(x).norm();
}

}  // namespace ltsg::astro
