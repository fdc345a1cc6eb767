// SPDX-License-Identifier: MIT
// The Chief's VNB frame (paper §II.A, SPEC §1): x along v_c, y along the orbit normal
// r_c x x, z = x cross y.
#pragma once

#include "ltsg/common/types.hpp"

namespace ltsg::astro {

/// Returns vnb_R_eci, whose rows are the VNB axes in ECI, so r_vnb = vnb_R_eci * r_eci.
/// Precondition: chief position and velocity non-zero and not parallel.
Matrix3 VnbRotationFromEci(const State& chief_eci);

/// Returns the relative state x - chief expressed in the (non-rotating, instantaneous) VNB axes.
/// Velocities are rotated, not differentiated in the rotating frame, as the paper's figures do.
State RelativeStateVnb(const State& chief_eci, const State& x_eci);

}  // namespace ltsg::astro
