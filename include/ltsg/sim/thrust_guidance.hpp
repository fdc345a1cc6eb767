// SPDX-License-Identifier: MIT
// A guidance that commands the thrust itself instead of a time shift (the MPC peer,
// docs/peers.md). RunMission flies it on the same plant and judges it by the same exact
// constraints as the shift governors: it plans every period_steps() control steps and its first
// input is held in between (zero-order hold).
#pragma once

#include "ltsg/common/types.hpp"

namespace ltsg::sim {

/// What one planning update did (counted into MissionCounters by RunMission).
struct GuidanceUpdate {
  enum class Solve { kOptimal, kInfeasible, kIterationLimit, kFailed };
  Vector3 u_km_s2 = Vector3::Zero();  ///< thrust to hold until the next update, |u| <= u_max
  Solve solve = Solve::kOptimal;
  /// The plan was infeasible and u is the relaxed plan's (its cone rows priced, not imposed).
  bool relaxed = false;
  /// The solve failed and u is the documented fallback (the previous plan's next input, or 0).
  bool fallback = false;
  /// The state is outside the range where the planner's linear model holds (counted, flown).
  bool outside_validity = false;
  long iterations = 0;  ///< solver iterations
  double time_s = 0.0;  ///< wall clock of the update
};

class ThrustGuidance {
 public:
  virtual ~ThrustGuidance() = default;
  /// Control steps between two updates (>= 1).
  virtual int period_steps() const = 0;
  /// Plans from the Deputy's ECI state at control step k. Never throws for a failed solve: the
  /// update says what happened and carries the fallback thrust.
  virtual GuidanceUpdate Update(long k, const State& deputy) = 0;
};

}  // namespace ltsg::sim
