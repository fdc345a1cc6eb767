// SPDX-License-Identifier: MIT
#include "ltsg/control/linearization.hpp"

#include "ltsg/astro/two_body.hpp"

namespace ltsg::control {

ContinuousSystem LinearizeTwoBody(const Vector3& r_ref_km, double mu_km3_s2) {
  ContinuousSystem sys;
  sys.A.setZero();
  sys.A.topRightCorner<3, 3>().setIdentity();
  sys.A.bottomLeftCorner<3, 3>() = astro::GravityGradient(r_ref_km, mu_km3_s2);
  sys.B.setZero();
  sys.B.bottomRows<3>().setIdentity();
  return sys;
}

}  // namespace ltsg::control
