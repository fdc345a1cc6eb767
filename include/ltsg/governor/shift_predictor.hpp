// SPDX-License-Identifier: MIT
// The governor's view of a learned time-shift predictor (paper §IV, SPEC §6): it observes the
// Chief and Deputy at every update and proposes a shift. The hybrid governor verifies every
// proposal, so a predictor can be wrong but never unsafe.
#pragma once

#include "ltsg/common/types.hpp"

namespace ltsg::governor {

/// What a predictor proposes at one update.
struct ShiftPrediction {
  bool available = false;  ///< false: no model applies yet (window not full)
  double t_back_s = 0.0;   ///< proposed shift, s; may be NaN or out of range (the caller checks)
  int phase = -1;          ///< index of the phase model used (-1 when not available)
};

/// Learned shift predictor. Implementations are stateful (they keep the sample history) and
/// must not allocate in Observe or Predict after construction.
class ShiftPredictor {
 public:
  virtual ~ShiftPredictor() = default;
  /// Forgets the history (start of a mission).
  virtual void Reset() = 0;
  /// Records the states at an update, before the governor decides. `t_back_prev_s` is the shift
  /// in force (-period at the first update, when there is none).
  virtual void Observe(double time_s,
                       const State& chief_eci,
                       const State& deputy_eci,
                       double t_back_prev_s) = 0;
  /// Proposes a shift for the last observed update.
  virtual ShiftPrediction Predict() = 0;
};

}  // namespace ltsg::governor
