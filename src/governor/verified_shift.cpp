// SPDX-License-Identifier: MIT
#include "ltsg/governor/verified_shift.hpp"

namespace ltsg::governor {

void VerifiedShift::Reset(double t_back_s) {
  *this = VerifiedShift();
  t_back_s_ = t_back_s;
}

void VerifiedShift::Record(long k,
                           const State& deputy,
                           double t_back_s,
                           const PredictionResult& p) {
  t_back_s_ = t_back_s;
  current_ = true;
  cursor_k_ = k;
  cursor_x_ = deputy;
  forever_ = p.feasible && p.certified;
  violation_k_.reset();
  if (p.feasible) {
    end_k_ = k + p.steps;
    end_x_ = p.final_state;
  } else {
    violation_k_ = k + p.violation_step;
    end_k_ = *violation_k_ - 1;  // the states before the violation passed
  }
}

bool VerifiedShift::Follow(const ClosedLoopModel& model, long k, const State& deputy, long* steps) {
  if (!current_ || k < cursor_k_ || k - cursor_k_ > model.horizon_steps()) {
    current_ = false;
    return false;
  }
  State x = cursor_x_;
  for (long j = cursor_k_; j < k; ++j) x = model.Propagate(x, model.Control(j, x, t_back_s_));
  *steps += k - cursor_k_;
  // Bit for bit (a NaN compares unequal): the plant is the prediction, so its verification
  // still holds and extends from its own end.
  current_ = x == deputy;
  if (current_) {
    cursor_k_ = k;
    cursor_x_ = deputy;
  }
  return current_;
}

long VerifiedShift::Extend(const ClosedLoopModel& model,
                           long until,
                           const TerminalCertificate* certificate) {
  if (!current_ || forever_ || violation_k_ || until <= end_k_) return 0;
  const long n = until - end_k_;
  const PredictionResult p =
      PredictClosedLoop(model, end_k_, end_x_, t_back_s_, static_cast<int>(n), certificate);
  if (p.feasible && p.certified) {
    forever_ = true;
  } else if (p.feasible) {
    end_k_ += p.steps;
    end_x_ = p.final_state;
  } else {
    violation_k_ = end_k_ + p.violation_step;
    end_k_ = *violation_k_ - 1;
  }
  return p.steps;
}

}  // namespace ltsg::governor
