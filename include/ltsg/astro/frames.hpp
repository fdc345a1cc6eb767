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

/// Relative state of x with respect to `chief`, expressed in the Chief's rotating VNB frame
/// (position km; velocity km/s as seen in that frame, whose rate is v x a / |v|^2 under
/// two-body gravity of mu_km3_s2).
State ToRotatingVnb(const State& chief, const State& x, double mu_km3_s2);
/// Inverse of ToRotatingVnb, possibly for another Chief: the ECI state with that relative state.
State FromRotatingVnb(const State& chief, const State& rel, double mu_km3_s2);

/// Returns lvlh_R_eci for the Chief's LVLH (Hill, RSW) frame: x radial outward (r_c / |r_c|),
/// z along the orbit normal (r_c x v_c), y = z cross x (along the track, v_c's side).
/// Precondition: chief position and velocity non-zero and not parallel.
Matrix3 LvlhRotationFromEci(const State& chief_eci);
/// Relative state of x with respect to `chief` in the Chief's rotating LVLH frame (position km;
/// velocity km/s as seen in that frame, whose rate is r x v / |r|^2).
State ToRotatingLvlh(const State& chief, const State& x);
/// Inverse of ToRotatingLvlh: the ECI state with that relative state.
State FromRotatingLvlh(const State& chief, const State& rel);

/// Argument of latitude of an inclined orbit state, rad in (-pi, pi].
double ArgumentOfLatitude(const State& x);

}  // namespace ltsg::astro
