// SPDX-License-Identifier: MIT
// The shift in force and how far ahead it is verified (SPEC §5): a kept shift is verified only
// up to the end of the horizon of the prediction that accepted it. While the plant flies that
// prediction bit for bit, its verification is extended by simulating the new tail only.
#pragma once

#include <optional>

#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/governor/prediction.hpp"

namespace ltsg::governor {

/// One vehicle's record of its shift in force. Not thread-safe; allocation-free.
/// Class invariant: when current(), every state from the cursor step to verified_until() of the
/// closed loop with t_back_s() held, started from the cursor state, satisfies the constraints.
class VerifiedShift {
 public:
  /// Forgets every verification: `t_back_s` is in force, verified nowhere.
  void Reset(double t_back_s);

  /// Records prediction `p` of `t_back_s` from `deputy` at step k: verified to its horizon's end
  /// (or its budget-cut end), for every later step when certified, or up to a violation.
  void Record(long k, const State& deputy, double t_back_s, const PredictionResult& p);

  /// Moves the cursor to step k along the recorded prediction (k - cursor control steps, added
  /// to *steps) and returns whether `deputy` is the state it reaches there, bit for bit: the
  /// plant flew the prediction. Otherwise, or when k is behind the cursor or more than a horizon
  /// ahead of it (nothing simulated), the record is stale until the next Record.
  bool Follow(const ClosedLoopModel& model, long k, const State& deputy, long* steps);

  /// Extends the verification to step `until` by simulating its tail only, from the last
  /// verified state. Returns the control steps simulated. Does nothing unless current(), not
  /// verified forever and free of a predicted violation.
  long Extend(const ClosedLoopModel& model, long until, const TerminalCertificate* certificate);

  double t_back_s() const { return t_back_s_; }
  /// True when the record describes the trajectory the plant is on (last Record or Follow).
  bool current() const { return current_; }
  /// Step of the cursor: where the record was last confirmed (valid when current()).
  long cursor_step() const { return cursor_k_; }
  /// Last step whose state is verified; empty when every later step is (certified). Meaningful
  /// only when current().
  std::optional<long> verified_until() const {
    return forever_ ? std::nullopt : std::optional<long>(end_k_);
  }
  /// Step at which the recorded prediction found the first violation, if it found one.
  std::optional<long> violation_step() const { return violation_k_; }
  /// True when current() and every step from k to k + steps is verified.
  bool VerifiedThrough(long k, long steps) const {
    return current_ && (forever_ || end_k_ >= k + steps);
  }

 private:
  double t_back_s_ = 0.0;
  bool current_ = false;
  long cursor_k_ = 0;
  State cursor_x_ = State::Zero();  // state at cursor_k_ on the recorded trajectory
  bool forever_ = false;            // certified: every later step verified
  long end_k_ = -1;                 // last verified step
  State end_x_ = State::Zero();     // state at end_k_ (extendable unless a violation is known)
  std::optional<long> violation_k_;
};

}  // namespace ltsg::governor
