// SPDX-License-Identifier: MIT
// The conventional Time Shift Governor (paper §III, SPEC §5): initial shift from the closest
// point of the Chief's orbit, then bisection on [t_back_prev, 0] at every update.
#pragma once

#include <cstdint>
#include <string>

#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/governor/prediction.hpp"

namespace ltsg::governor {

/// How a candidate shift is verified (issue #3).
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
  /// Backward step of the initial-shift search when the closest point is infeasible, s (> 0).
  double initial_search_step_s = 0.1;
  /// Re-verify a shift that would be kept unverified and, when it fails, back off from it by
  /// tolerance_s, 2 tolerance_s, 4 ... until one verifies. Off for the nominal plant, where the
  /// kept shift is feasible by construction; on for plants that differ from the model.
  bool recover_held = false;
  /// Throws std::invalid_argument naming the field when a value is out of range.
  void Validate() const;
};

/// What one governor update did (Ceres Summary shape).
struct UpdateSummary {
  enum class Termination {
    kReachedZero,  ///< t_back = 0 verified: the governor is finished
    kImproved,     ///< a shift closer to 0 than the previous one verified
    kUnchanged,    ///< nothing closer to 0 verified; the previous shift is kept
    kRecovered,    ///< the previous shift failed re-verification; a more negative one verified
  };
  Termination termination = Termination::kUnchanged;
  double t_back_prev_s = 0.0;
  double t_back_s = 0.0;
  bool ran_bisection = false;
  int iterations = 0;       ///< bisection midpoints tested
  int predictions = 0;      ///< closed-loop predictions run (zero test + midpoints + others)
  long steps = 0;           ///< control steps simulated over all predictions
  int accepted = 0;         ///< predictions that verified (certified ones included)
  long accepted_steps = 0;
  int certified = 0;        ///< accepted early by the certificate
  /// Sum of PredictionResult::saturated_until over accepted predictions: the accepted steps no
  /// terminal set in the linear region of the control could save.
  long accepted_saturated_steps = 0;
  long rejected_steps = 0;
  double time_s = 0.0;      ///< wall time of the update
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
/// How an update that moved the shift from `t_back_prev_s` to `t_back_s` terminated.
UpdateSummary::Termination TerminationOf(double t_back_prev_s, double t_back_s);

/// Result of the initial time-shift search.
/// Runs one prediction and adds its work to *summary; returns its verdict.
bool Verify(const ClosedLoopModel& model, long k, const State& deputy, double t_back_s,
            const TerminalCertificate* certificate, UpdateSummary* summary);

struct InitialShiftSummary {
  bool feasible = false;
  double t_back_s = 0.0;            ///< feasible initial shift (valid when feasible)
  double closest_shift_s = 0.0;     ///< shift of the Chief orbit point closest to the Deputy
  double closest_distance_km = 0.0;
  int predictions = 0;
  long steps = 0;
  double time_s = 0.0;
  bool learned = false;  ///< the shift came from a verified prediction
  std::string message;
};

/// Finds the initial shift: the closest Chief-orbit point over [-P, 0] (position distance), then
/// backwards in steps of initial_search_step_s until a prediction is feasible. Infeasible
/// (feasible = false, with a message) when nothing within one period verifies.
InitialShiftSummary FindInitialShift(const ClosedLoopModel& model, long k0, const State& deputy,
                                     const TsgOptions& options,
                                     const TerminalCertificate* certificate = nullptr);

/// Bisection TSG update. Stateless and const: safe to share between threads.
class TsgBisection {
 public:
  /// Throws std::invalid_argument for bad options, or when options.verification is kCertified
  /// and no certificate is given. The certificate (if any) must outlive this object.
  TsgBisection(const ClosedLoopModel& model, const TsgOptions& options,
               const TerminalCertificate* certificate = nullptr);

  /// Returns the largest feasible shift in [t_back_prev_s, 0] found by bisection (0 tested
  /// first). Never returns less than t_back_prev_s. Precondition: t_back_prev_s <= 0.
  UpdateSummary Update(long k, const State& deputy, double t_back_prev_s) const;

  /// Runs the bisection only (no zero test) on [lo_s, 0], adding its work to *summary.
  /// Returns the best verified shift (lo_s if none). Used by hybrid governors.
  double Bisect(long k, const State& deputy, double lo_s, UpdateSummary* summary) const;
  /// Verifies `held_s` (unless `held_failed`) and, if it fails, returns the first shift of
  /// held_s - tolerance_s 2^j (j = 0, 1, ...) within one period that verifies; held_s if none.
  double Recover(long k, const State& deputy, double held_s, bool held_failed,
                 UpdateSummary* summary) const;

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
