// SPDX-License-Identifier: MIT
#include "ltsg/governor/expert_shadow.hpp"

#include <limits>

namespace ltsg::governor {

ExpertShadow::ExpertShadow(ShiftGovernor& flown,
                           const ClosedLoopModel& model,
                           const TsgOptions& expert,
                           const TerminalCertificate* certificate)
    : flown_(&flown), model_(&model), expert_(model, expert, certificate) {}

InitialShiftSummary ExpertShadow::Initialize(long k0, const State& deputy) {
  labels_.clear();
  const InitialShiftSummary e =
      FindInitialShift(*model_, k0, deputy, expert_.options(), expert_.certificate());
  // No shift is in force before the first update: one period away from 0 (SPEC §6).
  labels_.push_back({k0, model_->shift_sign() * model_->period_s(),
                     e.feasible ? e.t_back_s : std::numeric_limits<double>::quiet_NaN(),
                     !e.feasible});
  InitialShiftSummary s = flown_->Initialize(k0, deputy);
  held_ = flown_->held();
  return s;
}

UpdateSummary ExpertShadow::Update(long k, const State& deputy) {
  // The expert starts from a copy of the flown governor's record: the same shift in force and
  // the same verification, so its answer is the TSG dataset's label for this state.
  VerifiedShift shadow = flown_->held();
  const double prev = shadow.t_back_s();
  const UpdateSummary e = expert_.Update(k, deputy, &shadow);
  labels_.push_back({k, prev, shadow.t_back_s(), e.unverified});
  UpdateSummary u = flown_->Update(k, deputy);
  held_ = flown_->held();
  return u;
}

}  // namespace ltsg::governor
