// SPDX-License-Identifier: MIT
// Linearization of the controlled two-body dynamics about a reference state (paper §II.C).
#pragma once

#include "ltsg/common/types.hpp"

namespace ltsg::control {

/// Continuous-time model d(dx)/dt = A dx + B u (dims 6x6, 6x3).
struct ContinuousSystem {
  Matrix6 A;
  Matrix63 B;
};

/// Returns A = [0 I; G(r) 0], B = [0; I] about the reference position r_ref_km.
ContinuousSystem LinearizeTwoBody(const Vector3& r_ref_km, double mu_km3_s2);

}  // namespace ltsg::control
