// SPDX-License-Identifier: MIT
// The hybrid learning-based TSG (paper Algorithm 1, SPEC §6): a learned predictor proposes the
// shift, one closed-loop prediction verifies it, and the bisection TSG is the fallback after
// N1 consecutive unchanged or N2 consecutive rejected proposals.
#pragma once

#include "ltsg/governor/shift_governor.hpp"
#include "ltsg/governor/shift_predictor.hpp"

namespace ltsg::governor {

/// When the network's proposal is flown and when a bisection takes over (paper Algorithm 1).
struct HybridRule {
  /// Consecutive unchanged proposals before a bisection (>= 1). SPEC §6 [D]: 5.
  int n1 = 5;
  /// Consecutive rejected proposals before a bisection (>= 1). SPEC §6 [D]: 3.
  int n2 = 3;
  /// A proposal within eps_s of the previous shift counts as unchanged, s (>= 0). Paper: 1e-10.
  double eps_s = 1e-10;
  /// Beyond Algorithm 1: when the network leaves the shift where it is, verify one more
  /// candidate that continues the shift's rate of change between its last two changes.
  bool extrapolate = false;
  /// Beyond Algorithm 1: candidates verified side by side (1 to kMaxLanes; docs/learning.md,
  /// "Candidates in lanes"). For a proposal that moves the shift from t_prev to c, lane i of L
  /// tries t_prev + (c - t_prev) 2 i / L (i = 1..L, clipped to 0): L = 4 tries half, all, one
  /// and a half and twice the proposed change. The verified candidate closest to 0 is flown.
  /// With 3 lanes or more, when the network gives no change (no prediction yet, or one that
  /// clips to the shift in force) or every candidate fails, the lanes try a ladder instead of
  /// extrapolating (2 lanes would make it 0 and one tolerance, which crawls): rungs
  /// toward 0 from the bisection's tolerance to 0 itself, about geometric (powers of 2 of the
  /// tolerance). A failed ladder stands in for a bisection that found nothing: N1 and N2 count
  /// again from 0. 1: the proposal alone (Algorithm 1).
  int lanes = 1;
  void Validate() const;
};

/// The hybrid rule and the TSG it verifies with and falls back to.
struct HybridOptions : HybridRule {
  TsgOptions tsg;  ///< verification mode, tolerance and the bisection fallback
  void Validate() const;
};

/// The shift a proposal is tried as (SPEC §6): clamped to the interval between `bound_s` (the
/// shift in force; at the first update, half a period on the approach side) and 0, and 0 when
/// within `tolerance_s` of it (a sigmoid never reaches 0).
double ClipProposal(double t_back_s, double bound_s, double tolerance_s);

/// Not thread-safe; one per mission. The predictor and certificate must outlive it.
class HybridGovernor final : public ShiftGovernor {
 public:
  HybridGovernor(const ClosedLoopModel& model,
                 ShiftPredictor& predictor,
                 const HybridOptions& options,
                 const TerminalCertificate* certificate = nullptr);

  /// Tries the predicted initial shift (one verification), else FindInitialShift.
  InitialShiftSummary Initialize(long k0, const State& deputy) override;
  UpdateSummary Update(long k, const State& deputy) override;

 private:
  /// One verification, its wall time added to s->verification_time_s; *p gets the prediction.
  bool VerifyTimed(
      long k, const State& deputy, double t_back_s, UpdateSummary* s, PredictionResult* p);
  /// Verifies the lanes' candidates for a proposal that moves the shift from prev to cand;
  /// returns the verified one closest to 0 (its prediction in *accepted), prev when none.
  double VerifyCandidates(long k,
                          const State& deputy,
                          double prev,
                          double cand,
                          UpdateSummary* s,
                          PredictionResult* accepted);
  /// Verifies shifts[0..n), ordered toward 0, in lanes; returns the index of the verified one
  /// closest to 0 (its prediction in *accepted), -1 when none verified.
  int VerifyClosest(long k,
                    const State& deputy,
                    const double* shifts,
                    int n,
                    UpdateSummary* s,
                    PredictionResult* accepted);
  /// The ladder of HybridRule::lanes toward 0 from prev, in one batch of lanes.
  void TryLadder(
      long k, const State& deputy, double prev, UpdateSummary* s, PredictionResult* accepted);
  void TryExtrapolation(
      long k, const State& deputy, double prev, UpdateSummary* s, PredictionResult* accepted);

  const ClosedLoopModel* model_;
  ShiftPredictor* predictor_;
  HybridOptions options_;
  TsgBisection bisection_;
  int unchanged_ = 0;  // consecutive unchanged proposals
  int rejected_ = 0;   // consecutive rejected proposals
  long k_change_ = 0;  // step of the last change of the shift
  double rate_ = 0.0;  // change of the shift per step between its last two changes, s/step
};

}  // namespace ltsg::governor
