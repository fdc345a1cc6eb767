// SPDX-License-Identifier: MIT
// The conventional Time Shift Governor (paper §III, SPEC §5): initial shift from the closest
// point of the Chief's orbit, then bisection between the shift in force and 0 at every update;
// a kept shift stays verified one horizon ahead, or the governor backs off or says so.
#pragma once

#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/governor/initial_shift.hpp"
#include "ltsg/governor/prediction.hpp"
#include "ltsg/governor/tsg_options.hpp"
#include "ltsg/governor/update_summary.hpp"
#include "ltsg/governor/verified_shift.hpp"

namespace ltsg::governor {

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

  /// Verify for several shifts side by side (PredictClosedLoopLanes): the budget left is shared
  /// equally between the lanes. Returns the mask of the lanes that verified (bit i: shifts[i]);
  /// results[i] receives each prediction. Precondition: results.size() == shifts.size().
  unsigned VerifyLanes(long k,
                       const State& deputy,
                       std::span<const double> shifts,
                       UpdateSummary* s,
                       std::span<PredictionResult> results) const;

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
  /// Steps each of `lanes` predictions may run within the update's budget (0: none left, and
  /// s->budget_limited set); the horizon when there is no budget.
  int StepsLeft(int lanes, UpdateSummary* s) const;

  const ClosedLoopModel* model_;
  TsgOptions options_;
  const TerminalCertificate* certificate_;
};

}  // namespace ltsg::governor
