// SPDX-License-Identifier: MIT
// Options of the bisection TSG (SPEC §5) and how it verifies a candidate shift.
#pragma once

namespace ltsg::governor {

/// How a candidate shift is verified (docs/certificate.md).
enum class Verification {
  kFull,       ///< simulate the whole horizon to accept (the paper's method)
  kCertified,  ///< accept as soon as the terminal certificate holds (same verdicts)
  kAuto,       ///< certified when a certificate is given, else full: the one default
};

struct TsgOptions {
  /// kAuto (the default of the library and of scenario files), kFull (paper) or kCertified
  /// (early acceptance); verdicts are identical.
  Verification verification = Verification::kAuto;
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

const char* ToString(Verification v);  ///< "full", "certified" or "auto", as in the scenario file

}  // namespace ltsg::governor
