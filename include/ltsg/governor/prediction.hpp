// SPDX-License-Identifier: MIT
// Closed-loop prediction with the time shift held constant (SPEC §5): the governor's
// feasibility test and its hot path. Stops at the first violation; allocates nothing.
#pragma once

#include <span>

#include "ltsg/constraints/constraint_set.hpp"
#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"

namespace ltsg::governor {

/// Outcome of one prediction.
struct PredictionResult {
  bool feasible = false;
  /// Control steps simulated (RK4 propagations over dt), <= horizon.
  int steps = 0;
  /// Step (from the start) of the first violation, -1 if none.
  int violation_step = -1;
  constraints::Violation violation = constraints::Violation::kNone;
  /// Accepted early by the terminal certificate (steps < horizon).
  bool certified = false;
  /// One past the last step whose thrust saturated (0: none). The control stays linear after
  /// it, so no certificate whose terminal set lies in the linear region can accept earlier. For
  /// a certified prediction it covers the whole horizon too (the certified set is unsaturated).
  int saturated_until = 0;
  /// Deputy state at step `steps` (the last state checked): the horizon's end when feasible and
  /// not certified, from which a held shift's verification is extended (VerifiedShift).
  State final_state = State::Zero();
};

/// Simulates the closed loop from the Deputy state at step k0 for `horizon_steps` control steps
/// with t_back_s held, checking h1 and h3 at every step (including the first and the last state)
/// and the thrust after saturation. Feasible iff nothing is violated. Cost: up to horizon_steps
/// RK4 propagations; returns at the first violation. With a certificate, it also returns
/// (feasible, certified) as soon as the tracking error enters the certified terminal set: the
/// verdict is the same as the full simulation's (docs/certificate.md), at a fraction of the cost.
PredictionResult PredictClosedLoop(const ClosedLoopModel& model,
                                   long k0,
                                   const State& deputy,
                                   double t_back_s,
                                   int horizon_steps,
                                   const TerminalCertificate* certificate = nullptr);

/// Same over the model's horizon (one Chief period).
inline PredictionResult PredictClosedLoop(const ClosedLoopModel& model,
                                          long k0,
                                          const State& deputy,
                                          double t_back_s,
                                          const TerminalCertificate* certificate = nullptr) {
  return PredictClosedLoop(model, k0, deputy, t_back_s, model.horizon_steps(), certificate);
}

/// Most candidate shifts one PredictClosedLoopLanes call simulates side by side.
inline constexpr int kMaxLanes = astro::kMaxRk4Lanes;

/// Simulates the closed loop from the same (k0, deputy) for each shift of `shifts` (1 to
/// kMaxLanes), the lanes interleaved step by step so that their independent dependency chains
/// overlap in the core (docs/learning.md, "Candidates in lanes"). results[i] equals
/// PredictClosedLoop(model, k0, deputy, shifts[i], horizon_steps, certificate) bit for bit; a
/// lane stops at its first violation or certificate, the call when every lane has stopped.
/// Precondition: results.size() == shifts.size(). Allocates nothing.
void PredictClosedLoopLanes(const ClosedLoopModel& model,
                            long k0,
                            const State& deputy,
                            std::span<const double> shifts,
                            int horizon_steps,
                            const TerminalCertificate* certificate,
                            std::span<PredictionResult> results);

}  // namespace ltsg::governor
