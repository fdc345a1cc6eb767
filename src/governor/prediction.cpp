// SPDX-License-Identifier: MIT
#include "ltsg/governor/prediction.hpp"

namespace ltsg::governor {

PredictionResult PredictClosedLoop(const ClosedLoopModel& model,
                                   long k0,
                                   const State& deputy,
                                   double t_back_s,
                                   int horizon_steps,
                                   const TerminalCertificate* certificate) {
  using constraints::Violation;
  const constraints::ConstraintSet& cs = model.constraints();
  PredictionResult result;
  State x = deputy;
  // Certified terminal level for this shift (0: none) and how often it is tested.
  const double r_cert = certificate != nullptr ? certificate->Radius(t_back_s) : 0.0;
  const double r2_cert = r_cert * r_cert;
  const int every = certificate != nullptr ? certificate->options().check_every_steps : 1;
  State e;
  bool saturated = false;
  for (int j = 0;; ++j) {
    const long k = k0 + j;
    const Violation v = cs.CheckState(model.ChiefAt(k), x);
    if (v != Violation::kNone) {
      result.violation = v;
      result.violation_step = j;
      result.steps = j;
      result.final_state = x;
      return result;
    }
    if (j == horizon_steps) break;
    const Vector3 u = model.Control(k, x, t_back_s, nullptr, &e, &saturated);
    if (saturated) result.saturated_until = j + 1;
    if (r2_cert > 0.0 && j % every == 0 && certificate->SquaredNorm(e) <= r2_cert) {
      result.feasible = true;  // states j .. horizon stay in the certified tube
      result.certified = true;
      result.steps = j;
      result.final_state = x;
      return result;
    }
    if (!cs.ThrustOk(u)) {  // saturation makes this unreachable unless u is NaN
      result.violation = Violation::kThrust;
      result.violation_step = j;
      result.steps = j;
      result.final_state = x;
      return result;
    }
    x = model.Propagate(x, u);
  }
  result.feasible = true;
  result.steps = horizon_steps;
  result.final_state = x;
  return result;
}

}  // namespace ltsg::governor
