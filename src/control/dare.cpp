// SPDX-License-Identifier: MIT
#include "ltsg/control/dare.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

#include "ltsg/common/check.hpp"

namespace ltsg::control {
namespace {

// Riccati operator Ric(S) = Q + A'SA - A'SB (R + B'SB)^-1 B'SA.
Matrix6 RiccatiOperator(
    const Matrix6& A, const Matrix63& B, const Matrix6& Q, const Matrix3& R, const Matrix6& S) {
  const Matrix3 m = R + B.transpose() * S * B;
  const Eigen::Matrix<double, 3, 6> bsa = B.transpose() * S * A;
  return Q + A.transpose() * S * A - bsa.transpose() * m.ldlt().solve(bsa);
}

}  // namespace

DareSummary SolveDare(const Matrix6& A,
                      const Matrix63& B,
                      const Matrix6& Q,
                      const Matrix3& R,
                      const DareOptions& options,
                      Matrix6* S,
                      GainMatrix* K) {
  LTSG_CHECK_ARG(S != nullptr && K != nullptr, "outputs must be non-null");
  LTSG_CHECK_ARG(options.max_iterations >= 1, "max_iterations must be >= 1");
  DareSummary summary;
  // Structured doubling (Chu, Fan, Lin 2005): H_k converges quadratically to S.
  const Matrix6 I = Matrix6::Identity();
  Matrix6 a = A;
  Matrix6 g = B * R.ldlt().solve(B.transpose());
  Matrix6 h = Q;
  for (int it = 1; it <= options.max_iterations; ++it) {
    summary.iterations = it;
    const Eigen::PartialPivLU<Matrix6> w(I + g * h);
    const Matrix6 w_a = w.solve(a);
    const Matrix6 w_g = w.solve(g);
    const Matrix6 h_next = h + a.transpose() * h * w_a;
    g = g + a * w_g * a.transpose();
    a = a * w_a;
    const double change = (h_next - h).norm() / h_next.norm();
    h = 0.5 * (h_next + h_next.transpose());
    if (!h.allFinite()) {
      summary.termination = DareTermination::kNotFinite;
      summary.message = "Riccati iterate became non-finite";
      return summary;
    }
    if (change <= options.tolerance) break;
  }
  *S = h;
  const Matrix3 m = R + B.transpose() * h * B;
  *K = m.ldlt().solve(B.transpose() * h * A);
  summary.relative_residual = (h - RiccatiOperator(A, B, Q, R, h)).norm() / h.norm();
  const Matrix6 closed = A - B * (*K);
  summary.spectral_radius = closed.eigenvalues().cwiseAbs().maxCoeff();
  if (!std::isfinite(summary.relative_residual) ||
      summary.relative_residual > options.max_relative_residual) {
    summary.termination = DareTermination::kNoConvergence;
    summary.message = "relative Riccati residual " + std::to_string(summary.relative_residual) +
                      " exceeds " + std::to_string(options.max_relative_residual) + " after " +
                      std::to_string(summary.iterations) + " doublings";
    return summary;
  }
  summary.termination = DareTermination::kConverged;
  summary.message = "converged";
  return summary;
}

}  // namespace ltsg::control
