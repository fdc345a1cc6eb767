// SPDX-License-Identifier: MIT
#include "ltsg/governor/prediction.hpp"

namespace ltsg::governor {

PredictionResult PredictClosedLoop(const ClosedLoopModel& model, long k0, const State& deputy,
                                   double t_back_s, int horizon_steps) {
  using constraints::Violation;
  const constraints::ConstraintSet& cs = model.constraints();
  PredictionResult result;
  State x = deputy;
  for (int j = 0;; ++j) {
    const long k = k0 + j;
    const Violation v = cs.CheckState(model.ChiefAt(k), x);
    if (v != Violation::kNone) {
      result.violation = v;
      result.violation_step = j;
      result.steps = j;
      return result;
    }
    if (j == horizon_steps) break;
    const Vector3 u = model.Control(k, x, t_back_s);
    if (!cs.ThrustOk(u)) {  // saturation makes this unreachable unless u is NaN
      result.violation = Violation::kThrust;
      result.violation_step = j;
      result.steps = j;
      return result;
    }
    x = model.Propagate(x, u);
  }
  result.feasible = true;
  result.steps = horizon_steps;
  return result;
}

}  // namespace ltsg::governor
