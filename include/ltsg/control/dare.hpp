// SPDX-License-Identifier: MIT
// Discrete algebraic Riccati equation (paper eq. 6) by the structured doubling algorithm.
#pragma once

#include <string>

#include "ltsg/common/types.hpp"

namespace ltsg::control {

struct DareOptions {
  /// Stop when the relative change of S between doublings is below this. (0, 1e-6].
  double tolerance = 1e-14;
  /// Doublings allowed; each squares the horizon, so 60 covers 2^60 steps. >= 1.
  int max_iterations = 60;
  /// Largest relative Riccati residual ||S - Ric(S)||_F / ||S||_F accepted as converged.
  double max_relative_residual = 1e-9;
};

enum class DareTermination { kConverged, kNoConvergence, kNotFinite };

/// What SolveDare did (Ceres Summary shape).
struct DareSummary {
  DareTermination termination = DareTermination::kNoConvergence;
  int iterations = 0;
  double relative_residual = 0.0;  ///< ||S - Ric(S)||_F / ||S||_F
  double spectral_radius = 0.0;    ///< of A - B K, < 1 when stabilizing
  std::string message;
  bool converged() const { return termination == DareTermination::kConverged; }
};

/// Solves S = Q + A'SA - A'SB (R + B'SB)^-1 B'SA for the stabilizing S and returns the gain
/// K = (B'SB + R)^-1 B'SA (paper eq. 5) in *K. Preconditions: Q symmetric >= 0, R > 0.
/// Never throws on non-convergence: the summary says what happened, and callers that cannot
/// proceed without a gain must check converged().
DareSummary SolveDare(const Matrix6& A,
                      const Matrix63& B,
                      const Matrix6& Q,
                      const Matrix3& R,
                      const DareOptions& options,
                      Matrix6* S,
                      GainMatrix* K);

}  // namespace ltsg::control
