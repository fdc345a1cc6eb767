// SPDX-License-Identifier: MIT
// The conventional Time Shift Governor (paper §III, SPEC §5): initial shift from the closest
// point of the Chief's orbit, then bisection between the shift in force and 0 at every update;
// a kept shift stays verified one horizon ahead, or the governor backs off or says so.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/governor/prediction.hpp"
#include "ltsg/governor/verified_shift.hpp"

namespace ltsg::governor {

/// How a candidate shift is verified (docs/certificate.md).
enum class Verification {
  kFull,       ///< simulate the whole horizon to accept (the paper's method)
  kCertified,  ///< accept as soon as the terminal certificate holds (same verdicts)
};

struct TsgOptions {
  /// kFull (paper) or kCertified (early acceptance); verdicts are identical.
  Verification verification = Verification::kFull;
  /// Bisection stops when the bracket is narrower than this, s (> 0). SPEC §5: 1e-3 s; the
  /// strict-docking scenario needs 1e-5 s (README).
  double tolerance_s = 1e-3;
  /// Bisection iterations allowed per update (>= 1). SPEC §5: 30.
  int max_iterations = 30;
  /// Try t_back = 0 before bisecting (SPEC §5); finishes the approach in one prediction.
  bool test_zero_first = true;
  /// Step of the initial-shift search away from 0 when the closest point is infeasible, s (> 0).
  double initial_search_step_s = 0.1;
  /// Control steps the predictions of one update may simulate in all (>= 0; 0: unlimited). When
  /// spent, the update keeps the best shift verified so far. Counted in steps, so the bound is
  /// deterministic; following and extending the kept shift (VerifiedShift, at most twice the
  /// steps since the last update) is not counted: it is what keeps the flown shift verified.
  long max_prediction_steps = 0;
  /// Throws std::invalid_argument naming the field when a value is out of range.
  void Validate() const;
};

/// What one governor update did (Ceres Summary shape).
struct UpdateSummary {
  enum class Termination {
    kReachedZero,  ///< t_back = 0 verified: the governor is finished
    kImproved,     ///< a shift closer to 0 than the previous one verified
    kUnchanged,    ///< nothing closer to 0 verified; the previous shift is kept
    kRecovered,    ///< the previous shift failed its verification; one farther from 0 verified
  };
  Termination termination = Termination::kUnchanged;
  long step = 0;  ///< control step k of the update
  double t_back_prev_s = 0.0;
  double t_back_s = 0.0;
  bool ran_bisection = false;
  int iterations = 0;   ///< bisection midpoints tested
  int predictions = 0;  ///< closed-loop predictions run (zero test + midpoints + others)
  long steps = 0;       ///< control steps simulated over all predictions
  int accepted = 0;     ///< predictions that verified (certified ones included)
  long accepted_steps = 0;
  int certified = 0;  ///< accepted early by the certificate
  /// Sum of PredictionResult::saturated_until over accepted predictions: the accepted steps no
  /// terminal set in the linear region of the control could save.
  long accepted_saturated_steps = 0;
  long rejected_steps = 0;
  /// Control steps spent following the kept shift's prediction and extending it (not in steps).
  long extension_steps = 0;
  /// TsgOptions::max_prediction_steps ran out: a prediction was cut or not started.
  bool budget_limited = false;
  /// No verified shift (SPEC §5): the shift in force is verified less than one horizon ahead
  /// and nothing else verified. Under the nominal plant, set only when a violation is predicted.
  bool unverified = false;
  /// Step of the violation predicted for the shift in force, when one is known.
  std::optional<long> predicted_violation_step;
  /// Last step verified for the shift in force; empty: every later step (certified), or none
  /// when `unverified` and the plant left the prediction.
  std::optional<long> verified_until_step;
  double time_s = 0.0;  ///< wall time of the update
  /// What a learned predictor contributed (hybrid governor only).
  enum class Learned : std::uint8_t {
    kNotUsed,    ///< no predictor (bisection TSG)
    kHeld,       ///< no prediction available (window not full): the shift was held
    kUnchanged,  ///< the prediction clipped to the previous shift
    kVerified,   ///< a new shift predicted and verified
    kRejected,   ///< predicted shift failed verification (or was not finite)
  };
  Learned learned = Learned::kNotUsed;
  /// The hybrid governor's extrapolated candidate (HybridOptions::extrapolate).
  enum class Extrapolation : std::uint8_t { kNotTried, kVerified, kRejected };
  Extrapolation extrapolation = Extrapolation::kNotTried;
  double inference_time_s = 0.0;     ///< wall time in the predictor
  double verification_time_s = 0.0;  ///< wall time verifying the predicted shift
  double bisection_time_s = 0.0;     ///< wall time in the bisection fallback
};
const char* ToString(Verification v);  ///< "full" or "certified", as in the scenario file
const char* ToString(UpdateSummary::Learned l);
const char* ToString(UpdateSummary::Termination t);
/// How an update that moved the shift from `t_back_prev_s` to `t_back_s` terminated (both on
/// the same side of 0).
UpdateSummary::Termination TerminationOf(double t_back_prev_s, double t_back_s);

/// Result of the initial time-shift search.
struct InitialShiftSummary {
  bool feasible = false;
  double t_back_s = 0.0;         ///< feasible initial shift (valid when feasible)
  double closest_shift_s = 0.0;  ///< shift of the Chief orbit point closest to the Deputy
  double closest_distance_km = 0.0;
  int predictions = 0;
  long steps = 0;
  double time_s = 0.0;
  bool learned = false;  ///< the shift came from a verified prediction
  /// The start is inside the contact radius: docked at t = 0 (t_back = 0, feasible).
  bool docked = false;
  /// Docked, but the prediction of t_back = 0 from the start finds a violation (the relative
  /// velocity carries the Deputy out of the contact radius): flagged as for an update.
  bool unverified = false;
  /// The prediction of t_back_s from the start (valid when feasible).
  PredictionResult prediction;
  std::string message;
};

/// Finds the initial shift (SPEC §5): the closest Chief-orbit point within half a period on
/// the approach side (position distance), then away from 0 in steps of initial_search_step_s
/// until a prediction is feasible. Infeasible (feasible = false, with a message) when nothing
/// within half a period verifies. A start inside the contact radius is docked: t_back = 0.
InitialShiftSummary FindInitialShift(const ClosedLoopModel& model,
                                     long k0,
                                     const State& deputy,
                                     const TsgOptions& options,
                                     const TerminalCertificate* certificate = nullptr);

/// Bisection TSG algorithms on one model. Stateless and const: safe to share between threads;
/// the state of one vehicle is its VerifiedShift.
class TsgBisection {
 public:
  /// Throws std::invalid_argument for bad options, or when options.verification is kCertified
  /// and no certificate is given. The certificate (if any) must outlive this object.
  TsgBisection(const ClosedLoopModel& model,
               const TsgOptions& options,
               const TerminalCertificate* certificate = nullptr);

  /// One update of the bisection TSG (SPEC §5) from the shift in force `*held`: follows its
  /// prediction to step k, tries 0, bisects toward 0, and when nothing closer verifies keeps
  /// the shift (Keep). Updates *held. Precondition: held->t_back_s() on the approach side.
  UpdateSummary Update(long k, const State& deputy, VerifiedShift* held) const;

  /// Runs one prediction of t_back_s from (k, deputy) over the horizon, within what is left of
  /// the update's budget, and adds its work to *s. Returns true when it verified the horizon
  /// (or certified it). *p, when non-null, receives the prediction. A prediction cut by the
  /// budget verifies nothing and sets s->budget_limited.
  bool Verify(long k,
              const State& deputy,
              double t_back_s,
              UpdateSummary* s,
              PredictionResult* p = nullptr) const;

  /// Moves toward 0 from `t_back_prev_s`: tests 0 first (test_zero_first), then bisects between
  /// the shift in force and 0. Returns the best shift verified, t_back_prev_s when none; then
  /// *accepted holds its prediction. Leaves the kept shift's verification to Keep.
  double Improve(long k,
                 const State& deputy,
                 double t_back_prev_s,
                 UpdateSummary* s,
                 PredictionResult* accepted) const;

  /// Runs the bisection only (no zero test) between `far_s` (the end assumed feasible) and 0,
  /// adding its work to *s. Returns the best verified shift (far_s if none); *accepted, when
  /// non-null, receives its prediction.
  double Bisect(long k,
                const State& deputy,
                double far_s,
                UpdateSummary* s,
                PredictionResult* accepted = nullptr) const;

  /// Makes sure the kept shift is verified one horizon ahead: extends its verification by the
  /// new tail when the plant is on its prediction, re-verifies it from `deputy` otherwise.
  /// Returns true when verified through k + horizon.
  bool CheckHeld(long k, const State& deputy, VerifiedShift* held, UpdateSummary* s) const;

  /// Keeps the shift in force: CheckHeld, and when that fails backs off away from 0 by
  /// tolerance_s 2^j (j = 0, 1, ...) within half a period until a shift verifies. When none
  /// does, the shift stays in force, verified only up to its predicted violation.
  void Keep(long k, const State& deputy, VerifiedShift* held, UpdateSummary* s) const;

  /// Fills the summary's verdict on the shift in force at step k: t_back_s, termination,
  /// verified_until_step, unverified and predicted_violation_step.
  void Conclude(long k, const VerifiedShift& held, UpdateSummary* s) const;

  const TsgOptions& options() const { return options_; }
  const ClosedLoopModel& model() const { return *model_; }
  /// The certificate used for verification (null when kFull).
  const TerminalCertificate* certificate() const { return certificate_; }

 private:
  const ClosedLoopModel* model_;
  TsgOptions options_;
  const TerminalCertificate* certificate_;
};

}  // namespace ltsg::governor
