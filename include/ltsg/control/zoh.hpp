// SPDX-License-Identifier: MIT
// Zero-order-hold discretization (SPEC §3: expm of [[A, B], [0, 0]] dt).
#pragma once

#include "ltsg/common/types.hpp"
#include "ltsg/control/linearization.hpp"

namespace ltsg::control {

/// Discrete-time model x+ = A_d x + B_d u over one hold period.
struct DiscreteSystem {
  Matrix6 A_d;
  Matrix63 B_d;
};

/// Returns the exact ZOH discretization over dt_s (> 0) via the 9x9 block matrix exponential.
DiscreteSystem DiscretizeZoh(const ContinuousSystem& sys, double dt_s);

}  // namespace ltsg::control
