// SPDX-License-Identifier: MIT
#include "ltsg/astro/frames.hpp"

#include "ltsg/common/check.hpp"

namespace ltsg::astro {

Matrix3 VnbRotationFromEci(const State& chief) {
  const Vector3 r = Position(chief);
  const Vector3 v = Velocity(chief);
  LTSG_CHECK_ARG(v.norm() > 0.0, "chief velocity must be non-zero");
  const Vector3 x = v.normalized();
  const Vector3 y_raw = r.cross(x);
  LTSG_CHECK_ARG(y_raw.norm() > 0.0, "chief position and velocity must not be parallel");
  const Vector3 y = y_raw.normalized();
  const Vector3 z = x.cross(y);
  Matrix3 vnb_R_eci;
  vnb_R_eci.row(0) = x.transpose();
  vnb_R_eci.row(1) = y.transpose();
  vnb_R_eci.row(2) = z.transpose();
  return vnb_R_eci;
}

State RelativeStateVnb(const State& chief, const State& x) {
  const Matrix3 vnb_R_eci = VnbRotationFromEci(chief);
  State rel;
  rel.head<3>() = vnb_R_eci * (Position(x) - Position(chief));
  rel.tail<3>() = vnb_R_eci * (Velocity(x) - Velocity(chief));
  return rel;
}

}  // namespace ltsg::astro
