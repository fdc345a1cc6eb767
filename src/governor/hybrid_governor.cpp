// SPDX-License-Identifier: MIT
#include "ltsg/governor/hybrid_governor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "ltsg/common/check.hpp"

namespace ltsg::governor {
namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

void HybridOptions::Validate() const {
  tsg.Validate();
  LTSG_CHECK_ARG(n1 >= 1, "learning.hybrid_n1 must be >= 1");
  LTSG_CHECK_ARG(n2 >= 1, "learning.hybrid_n2 must be >= 1");
  LTSG_CHECK_ARG(eps_s >= 0.0 && std::isfinite(eps_s), "learning.hybrid_eps_s must be >= 0");
}

HybridGovernor::HybridGovernor(const ClosedLoopModel& model, ShiftPredictor& predictor,
                               const HybridOptions& options, const TerminalCertificate* certificate)
    : model_(&model), predictor_(&predictor), options_(options),
      bisection_(model, options.tsg, certificate) {
  options.Validate();
}

InitialShiftSummary HybridGovernor::Initialize(long k0, const State& deputy) {
  const auto start = Clock::now();
  unchanged_ = rejected_ = 0;
  k_change_ = k0;
  rate_ = 0.0;
  predictor_->Reset();
  const double period = model_->period_s();
  InitialShiftSummary out;
  if (deputy.allFinite()) {
    predictor_->Observe(model_->TimeOfStep(k0), model_->ChiefAt(k0), deputy, -period);
    const ShiftPrediction p = predictor_->Predict();
    if (p.available && std::isfinite(p.t_back_s)) {
      const double s = SnapToZero(std::clamp(p.t_back_s, -period, 0.0));
      UpdateSummary work;
      const bool ok = Verify(*model_, k0, deputy, s, bisection_.certificate(), &work);
      out.predictions = work.predictions;
      out.steps = work.steps;
      if (ok) {
        out.feasible = true;
        out.learned = true;
        out.t_back_s = s;
        out.message = "feasible (predicted)";
        out.time_s = SecondsSince(start);
        t_back_s_ = s;
        return out;
      }
    }
  }
  InitialShiftSummary search =
      FindInitialShift(*model_, k0, deputy, options_.tsg, bisection_.certificate());
  search.predictions += out.predictions;
  search.steps += out.steps;
  search.time_s = SecondsSince(start);
  t_back_s_ = search.feasible ? search.t_back_s : 0.0;
  return search;
}

UpdateSummary HybridGovernor::Update(long k, const State& deputy) {
  const auto start = Clock::now();
  const double prev = t_back_s_;
  UpdateSummary s;
  s.t_back_prev_s = prev;
  s.t_back_s = prev;
  const auto t_inf = Clock::now();
  predictor_->Observe(model_->TimeOfStep(k), model_->ChiefAt(k), deputy, prev);
  const ShiftPrediction p = predictor_->Predict();
  s.inference_time_s = SecondsSince(t_inf);
  if (!p.available) {
    s.learned = UpdateSummary::Learned::kHeld;
  } else if (!std::isfinite(p.t_back_s)) {
    s.learned = UpdateSummary::Learned::kRejected;  // never verified, never commanded
    unchanged_ = 0;
    ++rejected_;
  } else {
    const double cand = SnapToZero(std::clamp(p.t_back_s, prev, 0.0));
    if (std::abs(cand - prev) < options_.eps_s) {
      // The held shift is the command either way, so it is not re-verified.
      s.learned = UpdateSummary::Learned::kUnchanged;
      rejected_ = 0;
      ++unchanged_;
    } else {
      if (VerifyTimed(k, deputy, cand, &s)) {
        s.learned = UpdateSummary::Learned::kVerified;
        s.t_back_s = cand;
        unchanged_ = rejected_ = 0;
      } else {
        s.learned = UpdateSummary::Learned::kRejected;
        unchanged_ = 0;
        ++rejected_;
      }
    }
  }
  if (options_.extrapolate && p.available && s.t_back_s == prev) {
    TryExtrapolation(k, deputy, prev, &s);
  }
  bool fallback = unchanged_ >= options_.n1 || rejected_ >= options_.n2;
  if (!fallback && options_.tsg.recover_held && s.t_back_s == prev) {
    // The kept shift is re-verified; if the plant has left it behind, the bisection recovers.
    fallback = !VerifyTimed(k, deputy, prev, &s);
  }
  if (fallback) {
    const auto t_bis = Clock::now();
    const UpdateSummary b = bisection_.Update(k, deputy, prev);
    s.bisection_time_s = SecondsSince(t_bis);
    s.ran_bisection = true;
    s.iterations = b.iterations;
    s.predictions += b.predictions;
    s.steps += b.steps;
    s.accepted += b.accepted;
    s.accepted_steps += b.accepted_steps;
    s.accepted_saturated_steps += b.accepted_saturated_steps;
    s.certified += b.certified;
    s.rejected_steps += b.rejected_steps;
    s.t_back_s = b.t_back_s;
    unchanged_ = rejected_ = 0;
  }
  if (s.t_back_s != prev && k > k_change_) {
    // A verified extrapolation doubles the trend, so a slow one cannot crawl: the candidates
    // grow until one fails, and each failure halves them.
    const double gain = s.extrapolation == UpdateSummary::Extrapolation::kVerified ? 2.0 : 1.0;
    rate_ = gain * (s.t_back_s - prev) / static_cast<double>(k - k_change_);
    k_change_ = k;
  }
  t_back_s_ = s.t_back_s;
  s.termination = TerminationOf(prev, s.t_back_s);
  s.time_s = SecondsSince(start);
  return s;
}

double HybridGovernor::SnapToZero(double t_back_s) const {
  return -t_back_s <= options_.tsg.tolerance_s ? 0.0 : t_back_s;  // a sigmoid never reaches 0
}

bool HybridGovernor::VerifyTimed(long k, const State& deputy, double t_back_s, UpdateSummary* s) {
  const auto start = Clock::now();
  const bool ok = Verify(*model_, k, deputy, t_back_s, bisection_.certificate(), s);
  s->verification_time_s += SecondsSince(start);
  return ok;
}

void HybridGovernor::TryExtrapolation(long k, const State& deputy, double prev, UpdateSummary* s) {
  if (!(rate_ > 0.0)) return;  // a shift that has not grown (or was recovered) gives no trend
  const double cand =
      SnapToZero(std::min(0.0, prev + rate_ * static_cast<double>(k - k_change_)));
  if (cand - prev < options_.eps_s) return;
  if (!VerifyTimed(k, deputy, cand, s)) {
    s->extrapolation = UpdateSummary::Extrapolation::kRejected;
    rate_ *= 0.5;  // the next candidate lands halfway
    return;
  }
  s->extrapolation = UpdateSummary::Extrapolation::kVerified;
  s->t_back_s = cand;
  unchanged_ = rejected_ = 0;
}

}  // namespace ltsg::governor
