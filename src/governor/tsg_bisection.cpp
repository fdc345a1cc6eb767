// SPDX-License-Identifier: MIT
#include "ltsg/governor/tsg_bisection.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "ltsg/common/check.hpp"

namespace ltsg::governor {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Golden-section iterations refining the closest point: shrinks a 2-node bracket below 1e-9 s.
constexpr int kClosestPointRefinements = 60;

}  // namespace

void TsgOptions::Validate() const {
  LTSG_CHECK_ARG(tolerance_s > 0.0 && std::isfinite(tolerance_s),
                 "governor.tolerance_s must be > 0");
  LTSG_CHECK_ARG(max_iterations >= 1, "governor.max_iterations must be >= 1");
  LTSG_CHECK_ARG(initial_search_step_s > 0.0 && std::isfinite(initial_search_step_s),
                 "governor.initial_search_step_s must be > 0");
}

const char* ToString(Verification v) { return v == Verification::kFull ? "full" : "certified"; }

const char* ToString(UpdateSummary::Termination t) {
  switch (t) {
    case UpdateSummary::Termination::kReachedZero:
      return "reached_zero";
    case UpdateSummary::Termination::kImproved:
      return "improved";
    case UpdateSummary::Termination::kUnchanged:
      return "unchanged";
    case UpdateSummary::Termination::kRecovered:
      return "recovered";
  }
  return "unknown";
}

const char* ToString(UpdateSummary::Learned l) {
  switch (l) {
    case UpdateSummary::Learned::kNotUsed: return "not_used";
    case UpdateSummary::Learned::kHeld: return "held";
    case UpdateSummary::Learned::kUnchanged: return "unchanged";
    case UpdateSummary::Learned::kVerified: return "verified";
    case UpdateSummary::Learned::kRejected: return "rejected";
  }
  return "unknown";
}

UpdateSummary::Termination TerminationOf(double t_back_prev_s, double t_back_s) {
  if (t_back_s == 0.0) return UpdateSummary::Termination::kReachedZero;
  if (t_back_s < t_back_prev_s) return UpdateSummary::Termination::kRecovered;
  return t_back_s > t_back_prev_s ? UpdateSummary::Termination::kImproved
                                  : UpdateSummary::Termination::kUnchanged;
}

bool Verify(const ClosedLoopModel& model, long k, const State& deputy, double t_back_s,
            const TerminalCertificate* certificate, UpdateSummary* summary) {
  const PredictionResult p = PredictClosedLoop(model, k, deputy, t_back_s, certificate);
  ++summary->predictions;
  summary->steps += p.steps;
  if (p.feasible) {
    ++summary->accepted;
    summary->accepted_steps += p.steps;
    summary->accepted_saturated_steps += p.saturated_until;
    if (p.certified) ++summary->certified;
  } else {
    summary->rejected_steps += p.steps;
  }
  return p.feasible;
}

InitialShiftSummary FindInitialShift(const ClosedLoopModel& model, long k0, const State& deputy,
                                     const TsgOptions& options,
                                     const TerminalCertificate* certificate) {
  options.Validate();
  const auto start = Clock::now();
  InitialShiftSummary out;
  if (!deputy.allFinite()) {
    out.message = "deputy state is not finite";
    out.time_s = SecondsSince(start);
    return out;
  }
  const astro::ChiefEphemeris& eph = model.ephemeris();
  const double t0 = model.TimeOfStep(k0);
  const double period = model.period_s();
  const Vector3 r_d = Position(deputy);
  auto distance = [&](double s) { return (Position(eph.StateAt(t0 + s)) - r_d).norm(); };

  // Coarse scan over the table nodes of [-P, 0], then golden-section refinement.
  const int n = eph.size();
  const double h = eph.step_s();
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i) {
    const double d = distance(-i * h);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  double a = std::max(-period, -(best + 1) * h);
  double b = std::min(0.0, -(best - 1) * h);
  const double inv_phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - inv_phi * (b - a);
  double d = a + inv_phi * (b - a);
  double fc = distance(c), fd = distance(d);
  for (int it = 0; it < kClosestPointRefinements; ++it) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - inv_phi * (b - a);
      fc = distance(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + inv_phi * (b - a);
      fd = distance(d);
    }
  }
  out.closest_shift_s = std::min(0.0, 0.5 * (a + b));
  out.closest_distance_km = distance(out.closest_shift_s);

  // SPEC §5: step backwards on a fine grid until a shift verifies.
  for (long j = 0;; ++j) {
    const double s = out.closest_shift_s - static_cast<double>(j) * options.initial_search_step_s;
    if (s < -period) break;
    const PredictionResult p = PredictClosedLoop(model, k0, deputy, s, certificate);
    ++out.predictions;
    out.steps += p.steps;
    if (p.feasible) {
      out.feasible = true;
      out.t_back_s = s;
      out.message = "feasible";
      out.time_s = SecondsSince(start);
      return out;
    }
  }
  out.message = "no feasible time shift within one period behind the closest point (" +
                std::to_string(out.closest_shift_s) + " s): the initial state is infeasible";
  out.time_s = SecondsSince(start);
  return out;
}

TsgBisection::TsgBisection(const ClosedLoopModel& model, const TsgOptions& options,
                           const TerminalCertificate* certificate)
    : model_(&model),
      options_(options),
      certificate_(options.verification == Verification::kCertified ? certificate : nullptr) {
  options.Validate();
  LTSG_CHECK_ARG(options.verification == Verification::kFull || certificate != nullptr,
                 "certified verification needs a TerminalCertificate");
}

double TsgBisection::Bisect(long k, const State& deputy, double lo_s,
                            UpdateSummary* summary) const {
  double lo = lo_s;
  double hi = 0.0;
  summary->ran_bisection = true;
  while (hi - lo > options_.tolerance_s && summary->iterations < options_.max_iterations) {
    const double mid = 0.5 * (lo + hi);
    ++summary->iterations;
    if (Verify(*model_, k, deputy, mid, certificate_, summary)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return lo;
}

UpdateSummary TsgBisection::Update(long k, const State& deputy, double t_back_prev_s) const {
  LTSG_CHECK_ARG(t_back_prev_s <= 0.0, "t_back_prev_s must be <= 0");
  const auto start = Clock::now();
  UpdateSummary s;
  s.ran_bisection = true;  // the zero test is part of the bisection update (SPEC §5)
  s.t_back_prev_s = t_back_prev_s;
  s.t_back_s = t_back_prev_s;
  // A held 0 is feasible by construction unless the plant differs from the model.
  bool zero_feasible = t_back_prev_s == 0.0 && !options_.recover_held;
  bool zero_tested = false;
  if (!zero_feasible && (options_.test_zero_first || t_back_prev_s == 0.0)) {
    zero_feasible = Verify(*model_, k, deputy, 0.0, certificate_, &s);
    zero_tested = true;
  }
  if (!zero_feasible && t_back_prev_s < 0.0) {
    s.t_back_s = Bisect(k, deputy, t_back_prev_s, &s);
    if (!options_.test_zero_first && 0.0 - s.t_back_s <= options_.tolerance_s) {
      // Without the zero test the bracket's upper end was never verified.
      zero_feasible = Verify(*model_, k, deputy, 0.0, certificate_, &s);
    }
  }
  if (!zero_feasible && options_.recover_held && s.t_back_s == t_back_prev_s) {
    s.t_back_s = Recover(k, deputy, t_back_prev_s, zero_tested && t_back_prev_s == 0.0, &s);
  }
  if (zero_feasible) s.t_back_s = 0.0;
  s.termination = TerminationOf(t_back_prev_s, s.t_back_s);
  s.time_s = SecondsSince(start);
  return s;
}

double TsgBisection::Recover(long k, const State& deputy, double held_s, bool held_failed,
                             UpdateSummary* summary) const {
  if (!held_failed && Verify(*model_, k, deputy, held_s, certificate_, summary)) return held_s;
  const double period = model_->period_s();
  for (double back = options_.tolerance_s; held_s - back >= -period; back *= 2.0) {
    if (Verify(*model_, k, deputy, held_s - back, certificate_, summary)) return held_s - back;
  }
  return held_s;  // nothing verifies within one period: keep the shift (the plant will tell)
}

}  // namespace ltsg::governor
