// SPDX-License-Identifier: MIT
// What one governor update and the initial-shift search did (Ceres Summary shape): the work,
// the verdict on the shift in force, and what a learned predictor contributed.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "ltsg/governor/prediction.hpp"

namespace ltsg::governor {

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
  /// HybridRule::lanes > 1: the flown candidate's change over the proposed change (1: the
  /// proposal itself, > 1: a lane closer to 0, < 1: farther); 0 when no proposal was flown.
  double candidate_scale = 0.0;
  /// The hybrid governor's ladder of lanes (HybridRule::lanes >= 3) when the network gave no
  /// change or its candidates failed.
  enum class Ladder : std::uint8_t { kNotTried, kVerified, kRejected };
  Ladder ladder = Ladder::kNotTried;
  double inference_time_s = 0.0;     ///< wall time in the predictor
  double verification_time_s = 0.0;  ///< wall time verifying the predicted shift
  double bisection_time_s = 0.0;     ///< wall time in the bisection fallback
};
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

}  // namespace ltsg::governor
