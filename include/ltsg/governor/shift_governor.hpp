// SPDX-License-Identifier: MIT
// A stateful time-shift governor stepped from a control loop: the interface the mission
// simulator and embedding code drive. TsgGovernor is the bisection TSG (SPEC §5).
#pragma once

#include "ltsg/governor/tsg_bisection.hpp"

namespace ltsg::governor {

/// Stateful governor holding t_back. Not thread-safe; one instance per mission.
class ShiftGovernor {
 public:
  virtual ~ShiftGovernor() = default;
  /// Computes the initial shift at step k0. On infeasible, t_back() is meaningless.
  virtual InitialShiftSummary Initialize(long k0, const State& deputy) = 0;
  /// Runs one update at step k (call every update period while !finished()).
  virtual UpdateSummary Update(long k, const State& deputy) = 0;
  /// Current time shift, s (<= 0).
  virtual double t_back_s() const = 0;
  /// True once t_back = 0: no more work is needed.
  bool finished() const { return t_back_s() == 0.0; }
};

/// The conventional bisection TSG as a stateful governor.
class TsgGovernor final : public ShiftGovernor {
 public:
  /// `certificate` is required for Verification::kCertified and must outlive the governor.
  TsgGovernor(const ClosedLoopModel& model, const TsgOptions& options,
              const TerminalCertificate* certificate = nullptr)
      : model_(&model), bisection_(model, options, certificate) {}

  InitialShiftSummary Initialize(long k0, const State& deputy) override {
    InitialShiftSummary s =
        FindInitialShift(*model_, k0, deputy, bisection_.options(), bisection_.certificate());
    t_back_s_ = s.feasible ? s.t_back_s : 0.0;
    return s;
  }

  UpdateSummary Update(long k, const State& deputy) override {
    UpdateSummary s = bisection_.Update(k, deputy, t_back_s_);
    t_back_s_ = s.t_back_s;
    return s;
  }

  double t_back_s() const override { return t_back_s_; }

 private:
  const ClosedLoopModel* model_;
  TsgBisection bisection_;
  double t_back_s_ = 0.0;
};

}  // namespace ltsg::governor
