// SPDX-License-Identifier: MIT
#include "ltsg/governor/tsg_bisection.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>

#include "ltsg/common/check.hpp"

namespace ltsg::governor {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// printf-style formatting of a message (the governor depends on Eigen only).
std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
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
  LTSG_CHECK_ARG(max_prediction_steps >= 0, "governor.max_prediction_steps must be >= 0");
}

const char* ToString(Verification v) {
  switch (v) {
    case Verification::kFull:
      return "full";
    case Verification::kCertified:
      return "certified";
    case Verification::kAuto:
      return "auto";
  }
  return "?";
}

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
    case UpdateSummary::Learned::kNotUsed:
      return "not_used";
    case UpdateSummary::Learned::kHeld:
      return "held";
    case UpdateSummary::Learned::kUnchanged:
      return "unchanged";
    case UpdateSummary::Learned::kVerified:
      return "verified";
    case UpdateSummary::Learned::kRejected:
      return "rejected";
  }
  return "unknown";
}

UpdateSummary::Termination TerminationOf(double t_back_prev_s, double t_back_s) {
  if (t_back_s == 0.0) return UpdateSummary::Termination::kReachedZero;
  if (std::abs(t_back_s) > std::abs(t_back_prev_s)) return UpdateSummary::Termination::kRecovered;
  return t_back_s != t_back_prev_s ? UpdateSummary::Termination::kImproved
                                   : UpdateSummary::Termination::kUnchanged;
}

namespace {

// The start is docked (SPEC §4): a soft contact (ConstraintSet::SoftContact), t_back = 0 from
// the first step.
InitialShiftSummary DockedStart(const ClosedLoopModel& model,
                                long k0,
                                const State& deputy,
                                double distance_km,
                                const TerminalCertificate* certificate,
                                Clock::time_point start) {
  InitialShiftSummary out;
  out.feasible = true;
  out.docked = true;
  out.closest_distance_km = distance_km;
  out.prediction = PredictClosedLoop(model, k0, deputy, 0.0, certificate);
  out.predictions = 1;
  out.steps = out.prediction.steps;
  out.unverified = !out.prediction.feasible;
  out.message = Format(
      "already docked: the start is %.6g km from the Chief, inside the contact "
      "radius (%.6g km)",
      distance_km, model.constraints().options().r_contact_km);
  if (out.unverified) {
    out.message += Format(", but t_back = 0 does not verify: %s predicted at t = %.6g s",
                          constraints::ToString(out.prediction.violation),
                          model.TimeOfStep(k0 + out.prediction.violation_step));
  }
  out.time_s = SecondsSince(start);
  return out;
}

}  // namespace

InitialShiftSummary FindInitialShift(const ClosedLoopModel& model,
                                     long k0,
                                     const State& deputy,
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
  const double sign = model.shift_sign();
  const double limit = model.max_shift_s();
  const Vector3 r_d = Position(deputy);
  const State chief0 = eph.StateAt(t0);
  const double d0 = (Position(chief0) - r_d).norm();
  if (model.constraints().SoftContact(chief0, deputy))
    return DockedStart(model, k0, deputy, d0, certificate, start);
  if (model.constraints().InContact(chief0, deputy)) {
    out.message = Format(
        "a hard contact, not a docking: the start is %.6g km from the Chief, inside the contact "
        "radius, at %.6g km/s, above the soft-docking bound",
        d0, (Velocity(deputy) - Velocity(chief0)).norm());
    out.time_s = SecondsSince(start);
    return out;
  }
  auto distance = [&](double s) { return (Position(eph.StateAt(t0 + s)) - r_d).norm(); };

  // Coarse scan over the table nodes within half a period on the approach side, then a
  // golden-section refinement (in shift space, so that -V-bar keeps its arithmetic).
  const double h = eph.step_s();
  const int n = static_cast<int>(std::ceil(limit / h));
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i) {
    const double d = distance(sign * std::min(i * h, limit));
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  double a = sign < 0.0 ? std::max(-limit, -(best + 1) * h) : std::max(0.0, (best - 1) * h);
  double b = sign < 0.0 ? std::min(0.0, -(best - 1) * h) : std::min(limit, (best + 1) * h);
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
  const double mid = 0.5 * (a + b);
  out.closest_shift_s = sign < 0.0 ? std::min(0.0, mid) : std::max(0.0, mid);
  out.closest_distance_km = distance(out.closest_shift_s);

  // SPEC §5: step away from 0 on a fine grid until a shift verifies, within half a period.
  for (long j = 0;; ++j) {
    const double s =
        out.closest_shift_s + sign * (static_cast<double>(j) * options.initial_search_step_s);
    if (std::abs(s) > limit) break;
    const PredictionResult p = PredictClosedLoop(model, k0, deputy, s, certificate);
    ++out.predictions;
    out.steps += p.steps;
    if (p.feasible) {
      out.feasible = true;
      out.t_back_s = s;
      out.prediction = p;
      out.message = "feasible";
      out.time_s = SecondsSince(start);
      return out;
    }
  }
  const bool minus = sign < 0.0;
  out.message = Format(
      "no feasible time shift within half a period on the approach side (%s: t_back in %s) "
      "from the closest point of the Chief's orbit (t_back = %.6g s, %.6g km away): the "
      "initial state is infeasible",
      minus ? "-V-bar" : "+V-bar",
      (minus ? Format("[%.6g, 0] s", -limit) : Format("[0, %.6g] s", limit)).c_str(),
      out.closest_shift_s, out.closest_distance_km);
  // A Deputy on the other side of the Chief needs the other approach (SPEC §4).
  const double along = sign * Velocity(chief0).dot(r_d - Position(chief0));
  if (along < 0.0) {
    out.message += Format(
        "; the Deputy is %s the Chief, so constraints.approach = \"%s\" may be "
        "what you meant",
        minus ? "ahead of" : "behind",
        constraints::ToString(minus ? constraints::ApproachSide::kPlusVbar
                                    : constraints::ApproachSide::kMinusVbar));
  }
  out.time_s = SecondsSince(start);
  return out;
}

TsgBisection::TsgBisection(const ClosedLoopModel& model,
                           const TsgOptions& options,
                           const TerminalCertificate* certificate)
    : model_(&model),
      options_(options),
      certificate_(options.verification == Verification::kFull ? nullptr : certificate) {
  options.Validate();
  LTSG_CHECK_ARG(options.verification != Verification::kCertified || certificate != nullptr,
                 "certified verification needs a TerminalCertificate");
  options_.verification = certificate_ != nullptr ? Verification::kCertified : Verification::kFull;
}

namespace {

// Adds one finished prediction of at most n steps (n < horizon: cut by the budget) to *s;
// returns whether it verified.
bool Account(const PredictionResult& p, int n, int horizon, UpdateSummary* s) {
  ++s->predictions;
  s->steps += p.steps;
  if (p.feasible && !p.certified && n < horizon) {  // cut by the budget: nothing verified
    s->budget_limited = true;
    return false;
  }
  if (p.feasible) {
    ++s->accepted;
    s->accepted_steps += p.steps;
    s->accepted_saturated_steps += p.saturated_until;
    if (p.certified) ++s->certified;
  } else {
    s->rejected_steps += p.steps;
  }
  return p.feasible;
}

}  // namespace

int TsgBisection::StepsLeft(int lanes, UpdateSummary* s) const {
  const int horizon = model_->horizon_steps();
  if (options_.max_prediction_steps == 0) return horizon;
  const long left = (options_.max_prediction_steps - s->steps) / lanes;
  if (left <= 0) s->budget_limited = true;
  return static_cast<int>(std::clamp<long>(left, 0, horizon));
}

bool TsgBisection::Verify(
    long k, const State& deputy, double t_back_s, UpdateSummary* s, PredictionResult* out) const {
  const int n = StepsLeft(1, s);
  if (n == 0) return false;
  const PredictionResult p = PredictClosedLoop(*model_, k, deputy, t_back_s, n, certificate_);
  if (out != nullptr) *out = p;
  return Account(p, n, model_->horizon_steps(), s);
}

unsigned TsgBisection::VerifyLanes(long k,
                                   const State& deputy,
                                   std::span<const double> shifts,
                                   UpdateSummary* s,
                                   std::span<PredictionResult> results) const {
  const int lanes = static_cast<int>(shifts.size());
  const int n = StepsLeft(lanes, s);
  if (n == 0) return 0;
  PredictClosedLoopLanes(*model_, k, deputy, shifts, n, certificate_, results);
  unsigned verified = 0;
  for (int i = 0; i < lanes; ++i) {
    if (Account(results[i], n, model_->horizon_steps(), s)) verified |= 1U << i;
  }
  return verified;
}

double TsgBisection::Bisect(
    long k, const State& deputy, double far_s, UpdateSummary* s, PredictionResult* accepted) const {
  double far = far_s;  // verified (or the shift in force)
  double near = 0.0;   // not verified
  s->ran_bisection = true;
  PredictionResult p;
  while (std::abs(near - far) > options_.tolerance_s && s->iterations < options_.max_iterations &&
         !s->budget_limited) {
    const double mid = 0.5 * (far + near);
    ++s->iterations;
    if (Verify(k, deputy, mid, s, &p)) {
      far = mid;
      if (accepted != nullptr) *accepted = p;
    } else {
      near = mid;
    }
  }
  return far;
}

double TsgBisection::Improve(long k,
                             const State& deputy,
                             double t_back_prev_s,
                             UpdateSummary* s,
                             PredictionResult* accepted) const {
  if (t_back_prev_s == 0.0) return 0.0;  // nothing closer to 0
  s->ran_bisection = true;               // the zero test is part of the bisection update (SPEC §5)
  PredictionResult p;
  if (options_.test_zero_first && Verify(k, deputy, 0.0, s, &p)) {
    *accepted = p;
    return 0.0;
  }
  const double best = Bisect(k, deputy, t_back_prev_s, s, accepted);
  // Without the zero test the bracket's end at 0 was never verified.
  if (!options_.test_zero_first && std::abs(best) <= options_.tolerance_s &&
      Verify(k, deputy, 0.0, s, &p)) {
    *accepted = p;
    return 0.0;
  }
  return best;
}

bool TsgBisection::CheckHeld(long k,
                             const State& deputy,
                             VerifiedShift* held,
                             UpdateSummary* s) const {
  const long horizon = model_->horizon_steps();
  if (held->current()) {
    s->extension_steps += held->Extend(*model_, k + horizon, certificate_);
  } else {
    // The plant left the prediction (model mismatch, or the caller's own plant): only a new
    // prediction from the state flown says anything about the kept shift.
    PredictionResult p;
    const int before = s->predictions;
    Verify(k, deputy, held->t_back_s(), s, &p);
    if (s->predictions > before) held->Record(k, deputy, held->t_back_s(), p);
  }
  return held->VerifiedThrough(k, horizon);
}

void TsgBisection::Keep(long k, const State& deputy, VerifiedShift* held, UpdateSummary* s) const {
  if (CheckHeld(k, deputy, held, s) || !held->violation_step()) return;
  const double held_s = held->t_back_s();
  const double away = model_->shift_sign();
  PredictionResult p;
  for (double back = options_.tolerance_s; std::abs(held_s + away * back) <= model_->max_shift_s();
       back *= 2.0) {
    const double cand = held_s + away * back;
    if (Verify(k, deputy, cand, s, &p)) {
      held->Record(k, deputy, cand, p);
      return;
    }
    if (s->budget_limited) return;
  }
}

void TsgBisection::Conclude(long k, const VerifiedShift& held, UpdateSummary* s) const {
  s->t_back_s = held.t_back_s();
  s->termination = TerminationOf(s->t_back_prev_s, s->t_back_s);
  const long horizon = model_->horizon_steps();
  s->verified_until_step.reset();
  s->predicted_violation_step.reset();
  if (held.current()) {
    s->verified_until_step = held.verified_until();
    s->predicted_violation_step = held.violation_step();
  } else {
    s->verified_until_step = k - 1;  // nothing about the state flown is verified
  }
  s->unverified = !held.VerifiedThrough(k, horizon);
}

UpdateSummary TsgBisection::Update(long k, const State& deputy, VerifiedShift* held) const {
  const double prev = held->t_back_s();
  LTSG_CHECK_ARG(model_->shift_sign() * prev >= 0.0,
                 "the shift in force must be on the approach side (t_back <= 0 for -V-bar, "
                 ">= 0 for +V-bar)");
  const auto start = Clock::now();
  UpdateSummary s;
  s.step = k;
  s.t_back_prev_s = prev;
  s.t_back_s = prev;
  held->Follow(*model_, k, deputy, &s.extension_steps);
  PredictionResult accepted;
  const double best = Improve(k, deputy, prev, &s, &accepted);
  if (best != prev) {
    held->Record(k, deputy, best, accepted);
  } else {
    Keep(k, deputy, held, &s);
  }
  Conclude(k, *held, &s);
  s.time_s = SecondsSince(start);
  return s;
}

}  // namespace ltsg::governor
