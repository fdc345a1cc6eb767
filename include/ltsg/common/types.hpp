// SPDX-License-Identifier: MIT
// State and matrix aliases shared by every module (SPEC §1: km, s, km/s, km/s^2, rad).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ltsg {

using Vector3 = Eigen::Vector3d;
/// Cartesian state [r km; v km/s] (dim 6), ECI unless the name says otherwise.
using State = Eigen::Matrix<double, 6, 1>;
using Matrix3 = Eigen::Matrix3d;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix63 = Eigen::Matrix<double, 6, 3>;
/// LQR gain (dim 3x6): u km/s^2 = -K [dr km; dv km/s].
using GainMatrix = Eigen::Matrix<double, 3, 6>;

inline Vector3 Position(const State& x) { return x.head<3>(); }
inline Vector3 Velocity(const State& x) { return x.tail<3>(); }

}  // namespace ltsg
