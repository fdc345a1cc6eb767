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
  HybridRule::Validate();
}

void HybridRule::Validate() const {
  LTSG_CHECK_ARG(n1 >= 1, "learning.hybrid_n1 must be >= 1");
  LTSG_CHECK_ARG(n2 >= 1, "learning.hybrid_n2 must be >= 1");
  LTSG_CHECK_ARG(eps_s >= 0.0 && std::isfinite(eps_s), "learning.hybrid_eps_s must be >= 0");
  LTSG_CHECK_ARG(lanes >= 1 && lanes <= kMaxLanes, "learning.hybrid_lanes must be in [1, 8]");
}

HybridGovernor::HybridGovernor(const ClosedLoopModel& model,
                               ShiftPredictor& predictor,
                               const HybridOptions& options,
                               const TerminalCertificate* certificate)
    : model_(&model),
      predictor_(&predictor),
      options_(options),
      bisection_(model, options.tsg, certificate) {
  options.Validate();
}

InitialShiftSummary HybridGovernor::Initialize(long k0, const State& deputy) {
  const auto start = Clock::now();
  unchanged_ = rejected_ = 0;
  k_change_ = k0;
  rate_ = 0.0;
  predictor_->Reset();
  held_.Reset(0.0);
  const double sign = model_->shift_sign();
  InitialShiftSummary out;
  const bool docked =
      deputy.allFinite() && model_->constraints().InContact(model_->ChiefAt(k0), deputy);
  if (deputy.allFinite() && !docked) {
    // No shift is in force yet: the feature says one period away from 0 (SPEC §6).
    predictor_->Observe(model_->TimeOfStep(k0), model_->ChiefAt(k0), deputy,
                        sign * model_->period_s());
    const ShiftPrediction p = predictor_->Predict();
    if (p.available && std::isfinite(p.t_back_s)) {
      const double s =
          ClipProposal(p.t_back_s, sign * model_->max_shift_s(), options_.tsg.tolerance_s);
      UpdateSummary work;
      PredictionResult pr;
      const bool ok = bisection_.Verify(k0, deputy, s, &work, &pr);
      out.predictions = work.predictions;
      out.steps = work.steps;
      if (ok) {
        out.feasible = true;
        out.learned = true;
        out.t_back_s = s;
        out.prediction = pr;
        out.message = "feasible (predicted)";
        out.time_s = SecondsSince(start);
        held_.Record(k0, deputy, s, pr);
        return out;
      }
    }
  }
  InitialShiftSummary search =
      FindInitialShift(*model_, k0, deputy, options_.tsg, bisection_.certificate());
  search.predictions += out.predictions;
  search.steps += out.steps;
  search.time_s = SecondsSince(start);
  if (search.feasible) held_.Record(k0, deputy, search.t_back_s, search.prediction);
  return search;
}

UpdateSummary HybridGovernor::Update(long k, const State& deputy) {
  const auto start = Clock::now();
  const double prev = held_.t_back_s();
  UpdateSummary s;
  s.step = k;
  s.t_back_prev_s = prev;
  s.t_back_s = prev;
  held_.Follow(*model_, k, deputy, &s.extension_steps);
  PredictionResult accepted;  // of the shift adopted at this update, if any
  const auto t_inf = Clock::now();
  predictor_->Observe(model_->TimeOfStep(k), model_->ChiefAt(k), deputy, prev);
  if (prev == 0.0) {
    // Nothing is closer to 0: only the zero shift's verification is kept up (no inference).
    bisection_.Keep(k, deputy, &held_, &s);
    bisection_.Conclude(k, held_, &s);
    s.time_s = SecondsSince(start);
    return s;
  }
  const ShiftPrediction p = predictor_->Predict();
  s.inference_time_s = SecondsSince(t_inf);
  if (!p.available) {
    s.learned = UpdateSummary::Learned::kHeld;
  } else if (!std::isfinite(p.t_back_s)) {
    s.learned = UpdateSummary::Learned::kRejected;  // never verified, never commanded
    unchanged_ = 0;
    ++rejected_;
  } else {
    const double cand = ClipProposal(p.t_back_s, prev, options_.tsg.tolerance_s);
    if (std::abs(cand - prev) < options_.eps_s) {
      // The held shift is the command either way; CheckHeld keeps it verified.
      s.learned = UpdateSummary::Learned::kUnchanged;
      rejected_ = 0;
      ++unchanged_;
    } else if (const double best = VerifyCandidates(k, deputy, prev, cand, &s, &accepted);
               best != prev) {
      s.learned = UpdateSummary::Learned::kVerified;
      s.t_back_s = best;
      s.candidate_scale = (best - prev) / (cand - prev);
      unchanged_ = rejected_ = 0;
    } else {
      s.learned = UpdateSummary::Learned::kRejected;
      unchanged_ = 0;
      ++rejected_;
    }
  }
  if (options_.lanes >= 3 && s.t_back_s == prev) {
    TryLadder(k, deputy, prev, &s, &accepted);
  } else if (options_.extrapolate && p.available && s.t_back_s == prev) {
    TryExtrapolation(k, deputy, prev, &s, &accepted);
  }
  bool fallback = unchanged_ >= options_.n1 || rejected_ >= options_.n2;
  if (!fallback && s.t_back_s == prev) {
    // The kept shift must stay verified one horizon ahead; when it is not, the bisection
    // looks for a better one, then backs off (Keep).
    const auto t_check = Clock::now();
    fallback = !bisection_.CheckHeld(k, deputy, &held_, &s) && !s.budget_limited;
    s.verification_time_s += SecondsSince(t_check);
  }
  if (fallback) {
    const auto t_bis = Clock::now();
    const double b = bisection_.Improve(k, deputy, prev, &s, &accepted);
    s.ran_bisection = true;
    if (b != prev) {
      s.t_back_s = b;
    } else {
      bisection_.Keep(k, deputy, &held_, &s);
    }
    s.bisection_time_s = SecondsSince(t_bis);
    unchanged_ = rejected_ = 0;
  }
  if (s.t_back_s != prev) held_.Record(k, deputy, s.t_back_s, accepted);
  bisection_.Conclude(k, held_, &s);
  if (s.t_back_s != prev && k > k_change_) {
    // A verified extrapolation doubles the trend, so a slow one cannot crawl: the candidates
    // grow until one fails, and each failure halves them.
    const double gain = s.extrapolation == UpdateSummary::Extrapolation::kVerified ? 2.0 : 1.0;
    rate_ = gain * (s.t_back_s - prev) / static_cast<double>(k - k_change_);
    k_change_ = k;
  }
  s.time_s = SecondsSince(start);
  return s;
}

double ClipProposal(double t_back_s, double bound_s, double tolerance_s) {
  const double c = std::clamp(t_back_s, std::min(bound_s, 0.0), std::max(bound_s, 0.0));
  return std::abs(c) <= tolerance_s ? 0.0 : c;
}

bool HybridGovernor::VerifyTimed(
    long k, const State& deputy, double t_back_s, UpdateSummary* s, PredictionResult* p) {
  const auto start = Clock::now();
  const bool ok = bisection_.Verify(k, deputy, t_back_s, s, p);
  s->verification_time_s += SecondsSince(start);
  return ok;
}

double HybridGovernor::VerifyCandidates(long k,
                                        const State& deputy,
                                        double prev,
                                        double cand,
                                        UpdateSummary* s,
                                        PredictionResult* accepted) {
  const int lanes = options_.lanes;
  if (lanes == 1) return VerifyTimed(k, deputy, cand, s, accepted) ? cand : prev;
  double shifts[kMaxLanes];
  int n = 0;
  for (int i = 1; i <= lanes; ++i) {
    const double c = prev + (cand - prev) * (2.0 * i / lanes);
    const double t = ClipProposal(c, prev, options_.tsg.tolerance_s);
    if (n > 0 && t == shifts[n - 1]) break;  // the rest clip to 0 as well
    shifts[n++] = t;
  }
  const int i = VerifyClosest(k, deputy, shifts, n, s, accepted);
  return i >= 0 ? shifts[i] : prev;
}

int HybridGovernor::VerifyClosest(long k,
                                  const State& deputy,
                                  const double* shifts,
                                  int n,
                                  UpdateSummary* s,
                                  PredictionResult* accepted) {
  PredictionResult results[kMaxLanes];
  const auto start = Clock::now();
  const unsigned verified = bisection_.VerifyLanes(k, deputy, {shifts, static_cast<std::size_t>(n)},
                                                   s, {results, static_cast<std::size_t>(n)});
  s->verification_time_s += SecondsSince(start);
  for (int i = n - 1; i >= 0; --i) {  // the lanes grow toward 0
    if ((verified >> i & 1U) != 0) {
      *accepted = results[i];
      return i;
    }
  }
  return -1;
}

void HybridGovernor::TryLadder(
    long k, const State& deputy, double prev, UpdateSummary* s, PredictionResult* accepted) {
  const int lanes = options_.lanes;
  double shifts[kMaxLanes];
  int n = 0;
  // Rung i < L moves the shift toward 0 by tol 2^floor(e (i - 1) / (L - 1)), where 2^e bounds
  // |prev| / tol: geometric from the bisection's tolerance to |prev|, in exact arithmetic (the
  // same rungs on every target, docs/flight.md). Rung L is 0.
  const double tol = options_.tsg.tolerance_s;
  int e = 0;
  std::frexp(std::abs(prev) / tol, &e);
  bool finest_at_tolerance = false;  // rung 1 (tol from prev, or 0) is in the ladder
  for (int i = 1; i <= lanes; ++i) {
    const double d = i == lanes ? std::abs(prev) : std::ldexp(tol, e * (i - 1) / (lanes - 1));
    const double t = ClipProposal(prev - std::copysign(d, prev), prev, tol);
    if (n > 0 && t == shifts[n - 1]) continue;
    if (std::abs(t - prev) < options_.eps_s) continue;
    finest_at_tolerance = finest_at_tolerance || i == 1;
    shifts[n++] = t;
  }
  if (n == 0) return;
  if (const int i = VerifyClosest(k, deputy, shifts, n, s, accepted); i >= 0) {
    s->ladder = UpdateSummary::Ladder::kVerified;
    s->t_back_s = shifts[i];
    unchanged_ = rejected_ = 0;
    return;
  }
  s->ladder = UpdateSummary::Ladder::kRejected;
  // Rungs down to one tolerance from prev leave the bisection nothing it could resolve (its
  // midpoints between the rungs fail too, when feasibility is monotone): the failed ladder
  // stands in for a bisection that found nothing, and the counts restart.
  if (!s->budget_limited && finest_at_tolerance) {
    unchanged_ = rejected_ = 0;
  }
}

void HybridGovernor::TryExtrapolation(
    long k, const State& deputy, double prev, UpdateSummary* s, PredictionResult* accepted) {
  const double sign = model_->shift_sign();
  // A shift that has not moved toward 0 (or was recovered) gives no trend.
  if (!(sign * rate_ < 0.0)) return;
  const double next = prev + rate_ * static_cast<double>(k - k_change_);
  const double cand = ClipProposal(next, prev, options_.tsg.tolerance_s);
  if (std::abs(cand - prev) < options_.eps_s) return;
  PredictionResult p;
  if (!VerifyTimed(k, deputy, cand, s, &p)) {
    s->extrapolation = UpdateSummary::Extrapolation::kRejected;
    rate_ *= 0.5;  // the next candidate lands halfway
    return;
  }
  s->extrapolation = UpdateSummary::Extrapolation::kVerified;
  s->t_back_s = cand;
  *accepted = p;
  unchanged_ = rejected_ = 0;
}

}  // namespace ltsg::governor
