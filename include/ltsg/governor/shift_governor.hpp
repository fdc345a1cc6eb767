// SPDX-License-Identifier: MIT
// A stateful time-shift governor stepped from a control loop: the interface the mission
// simulator and embedding code drive. TsgGovernor is the bisection TSG (SPEC §5).
#pragma once

#include "ltsg/governor/tsg_bisection.hpp"

namespace ltsg::governor {

/// Stateful governor holding t_back and how far ahead it is verified (VerifiedShift). Not
/// thread-safe; one instance per mission.
///
/// Flight-code contract (examples/governor_only.cpp; tested in hot_path_allocation_test.cpp and
/// hybrid_governor_test.cpp):
/// - Construction checks everything that can be wrong with the inputs: option ranges
///   (TsgOptions/HybridOptions::Validate), a certificate for certified verification, the
///   model's own options; it throws std::invalid_argument naming the option. Build the model,
///   certificate and governor before flight.
/// - Initialize (once, before the loop) and Update throw nothing on any state, and Update
///   allocates nothing, finite state or not: a non-finite or infeasible state is reported.
///   Initialize says feasible = false with a message; Update keeps the shift in force and sets
///   UpdateSummary::unverified (SPEC §5), and the next finite state is governed again. The work of
///   one update is bounded by TsgOptions::max_prediction_steps (UpdateSummary::budget_limited when
///   it binds).
/// - The caller flies model.Control(k, x, t_back_s()) and decides what an unverified update
///   means for its mission (abort, hold, continue); the governor never hides one.
class ShiftGovernor {
 public:
  virtual ~ShiftGovernor() = default;
  /// Computes the initial shift at step k0. On infeasible, t_back() is meaningless.
  virtual InitialShiftSummary Initialize(long k0, const State& deputy) = 0;
  /// Runs one update at step k (call every update period while !finished()).
  virtual UpdateSummary Update(long k, const State& deputy) = 0;
  /// Current time shift, s (<= 0 for -V-bar, >= 0 for +V-bar).
  double t_back_s() const { return held_.t_back_s(); }
  /// The shift in force and its verification.
  const VerifiedShift& held() const { return held_; }
  /// True once t_back = 0 is verified for every later step (certified) on the trajectory the
  /// plant flies: no more updates are needed. With full verification the zero shift's horizon
  /// ends, so updates go on extending it (cheap: the new tail only). A plant that differs from
  /// the model should keep calling Update until capture.
  bool finished() const {
    return held_.t_back_s() == 0.0 && held_.current() && !held_.verified_until();
  }

 protected:
  VerifiedShift held_;
};

/// The conventional bisection TSG as a stateful governor.
class TsgGovernor final : public ShiftGovernor {
 public:
  /// `certificate` is required for Verification::kCertified and must outlive the governor.
  TsgGovernor(const ClosedLoopModel& model,
              const TsgOptions& options,
              const TerminalCertificate* certificate = nullptr)
      : model_(&model), bisection_(model, options, certificate) {}

  InitialShiftSummary Initialize(long k0, const State& deputy) override {
    InitialShiftSummary s =
        FindInitialShift(*model_, k0, deputy, bisection_.options(), bisection_.certificate());
    held_.Reset(0.0);
    if (s.feasible) held_.Record(k0, deputy, s.t_back_s, s.prediction);
    return s;
  }

  UpdateSummary Update(long k, const State& deputy) override {
    return bisection_.Update(k, deputy, &held_);
  }

 private:
  const ClosedLoopModel* model_;
  TsgBisection bisection_;
};

}  // namespace ltsg::governor
