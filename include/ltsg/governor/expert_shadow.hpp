// SPDX-License-Identifier: MIT
// The bisection TSG as a shadow expert (DAgger, docs/learning.md "Learning from its own
// flights"): a governor flies, and at every update the TSG is asked what it would choose from
// the same state and the same shift in force, without flying it.
#pragma once

#include <vector>

#include "ltsg/governor/shift_governor.hpp"

namespace ltsg::governor {

/// Flies `flown` unchanged and records, at t = 0 and at every update, the expert's answer.
/// Not for flight code: it doubles the work of an update and records into a vector.
class ExpertShadow final : public ShiftGovernor {
 public:
  struct Label {
    long step = 0;
    double t_back_prev_s = 0.0;  ///< shift in force before the update (sign * period at t = 0)
    /// The shift the TSG commands from there: at t = 0 its initial shift (NaN when infeasible),
    /// later the result of its update, also when that update is unverified (it then keeps the
    /// shift in force, SPEC §5, as it would in its own flight).
    double expert_t_back_s = 0.0;
    bool expert_unverified = false;  ///< the TSG verified nothing one horizon ahead from there
  };

  /// `flown`, `model` and `certificate` must outlive the shadow; `expert` are the TSG's
  /// options (the scenario's, so that labels match the TSG datasets').
  ExpertShadow(ShiftGovernor& flown,
               const ClosedLoopModel& model,
               const TsgOptions& expert,
               const TerminalCertificate* certificate = nullptr);

  InitialShiftSummary Initialize(long k0, const State& deputy) override;
  UpdateSummary Update(long k, const State& deputy) override;

  /// One label per call of Initialize and Update, in order.
  const std::vector<Label>& labels() const { return labels_; }

 private:
  ShiftGovernor* flown_;
  const ClosedLoopModel* model_;
  TsgBisection expert_;
  std::vector<Label> labels_;
};

}  // namespace ltsg::governor
