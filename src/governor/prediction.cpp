// SPDX-License-Identifier: MIT
#include "ltsg/governor/prediction.hpp"

#include "ltsg/common/check.hpp"

namespace ltsg::governor {

PredictionResult PredictClosedLoop(const ClosedLoopModel& model,
                                   long k0,
                                   const State& deputy,
                                   double t_back_s,
                                   int horizon_steps,
                                   const TerminalCertificate* certificate) {
  // One lane of the batched loop: 19 % cheaper than a loop of its own (docs/performance.md).
  PredictionResult result;
  PredictClosedLoopLanes(model, k0, deputy, {&t_back_s, 1}, horizon_steps, certificate,
                         {&result, 1});
  return result;
}

void PredictClosedLoopLanes(const ClosedLoopModel& model,
                            long k0,
                            const State& deputy,
                            std::span<const double> shifts,
                            int horizon_steps,
                            const TerminalCertificate* certificate,
                            std::span<PredictionResult> results) {
  using constraints::Violation;
  const int n = static_cast<int>(shifts.size());
  LTSG_CHECK_ARG(n >= 1 && n <= kMaxLanes && results.size() == shifts.size(),
                 "PredictClosedLoopLanes: 1 to 8 shifts, one result each");
  const constraints::ConstraintSet& cs = model.constraints();
  const int every = certificate != nullptr ? certificate->options().check_every_steps : 1;
  // The running lanes are packed in slots [0, m): slot a simulates lane lane[a].
  int lane[kMaxLanes];
  State x[kMaxLanes];
  Vector3 u[kMaxLanes];
  double r2_cert[kMaxLanes];
  for (int i = 0; i < n; ++i) {
    lane[i] = i;
    x[i] = deputy;
    const double r = certificate != nullptr ? certificate->Radius(shifts[i]) : 0.0;
    r2_cert[i] = r * r;
    results[i] = PredictionResult{};
  }
  int m = n;
  // Stops the lane in slot a at step j and moves the last running lane into its slot.
  const auto stop = [&](int& a, int j, bool feasible, bool certified, Violation v) {
    PredictionResult& r = results[lane[a]];
    r.feasible = feasible;
    r.certified = certified;
    r.violation = v;
    r.violation_step = v != Violation::kNone ? j : -1;
    r.steps = j;
    r.final_state = x[a];
    --m;
    lane[a] = lane[m];
    x[a] = x[m];
    r2_cert[a] = r2_cert[m];
    --a;  // the slot holds another lane now
  };
  State e;
  bool saturated = false;
  for (int j = 0; m > 0; ++j) {
    const long k = k0 + j;
    const State chief = model.ChiefAt(k);
    for (int a = 0; a < m; ++a) {
      const Violation v = cs.CheckState(chief, x[a]);
      if (v != Violation::kNone) stop(a, j, false, false, v);
    }
    if (j == horizon_steps) {
      while (m > 0) {  // each stop moves the last running lane into slot 0
        int a = 0;
        stop(a, j, true, false, Violation::kNone);
      }
      break;
    }
    for (int a = 0; a < m; ++a) {
      const int i = lane[a];
      u[a] = model.Control(k, x[a], shifts[i], nullptr, &e, &saturated);
      if (saturated) results[i].saturated_until = j + 1;
      if (r2_cert[a] > 0.0 && j % every == 0 && certificate->SquaredNorm(e) <= r2_cert[a]) {
        stop(a, j, true, true, Violation::kNone);  // in the certified tube from here
      } else if (!cs.ThrustOk(u[a])) {
        stop(a, j, false, false, Violation::kThrust);
      }
    }
    model.PropagateLanes(m, x, u);
  }
}

}  // namespace ltsg::governor
