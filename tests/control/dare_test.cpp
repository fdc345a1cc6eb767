// SPDX-License-Identifier: MIT
#include "ltsg/control/dare.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "ltsg/astro/constants.hpp"
#include "ltsg/control/zoh.hpp"

namespace ltsg::control {
namespace {

// SDA converges quadratically to rounding; the residual is relative to ||S||.
constexpr double kResidualTol = 1e-12;
// Value iteration (Joseph form, symmetrized: the plain recursion drifts away after ~5000
// steps through the open-loop unstable mode) is an independent, linearly convergent
// reference; after 3000 steps it agrees to ~1e-9 relative.
constexpr double kValueIterationTol = 1e-8;

DiscreteSystem LeoSystem(double dt) {
  return DiscretizeZoh(LinearizeTwoBody(Vector3(-5223.5, -1450.7, -4105.7), astro::kEarthMu_km3_s2),
                       dt);
}

TEST(Dare, SolutionHasSmallResidualAndStabilizes) {
  const DiscreteSystem d = LeoSystem(1.0);
  const Matrix6 Q = (Eigen::Matrix<double, 6, 1>() << 10, 10, 10, 1, 1, 1).finished().asDiagonal();
  Matrix6 S;
  GainMatrix K;
  const DareSummary s = SolveDare(d.A_d, d.B_d, Q, Matrix3::Identity(), {}, &S, &K);
  ASSERT_TRUE(s.converged()) << s.message;
  EXPECT_LT(s.relative_residual, kResidualTol);
  EXPECT_LT(s.spectral_radius, 1.0);
  EXPECT_LT((S - S.transpose()).norm(), 1e-12 * S.norm());
  EXPECT_GT(S.eigenvalues().real().minCoeff(), 0.0);
}

TEST(Dare, AgreesWithRiccatiValueIteration) {
  const DiscreteSystem d = LeoSystem(2.0);
  const Matrix6 Q = Matrix6::Identity();
  const Matrix3 R = 2.0 * Matrix3::Identity();
  Matrix6 S;
  GainMatrix K;
  ASSERT_TRUE(SolveDare(d.A_d, d.B_d, Q, R, {}, &S, &K).converged());
  Matrix6 P = Q;
  for (int k = 0; k < 3000; ++k) {
    const Matrix3 m = R + d.B_d.transpose() * P * d.B_d;
    const GainMatrix Kk = m.ldlt().solve(d.B_d.transpose() * P * d.A_d);
    const Matrix6 acl = d.A_d - d.B_d * Kk;
    P = Q + acl.transpose() * P * acl + Kk.transpose() * R * Kk;
    P = 0.5 * (P + P.transpose());
  }
  EXPECT_LT(
      (K - (R + d.B_d.transpose() * S * d.B_d).ldlt().solve(d.B_d.transpose() * S * d.A_d)).norm(),
      1e-12);
  EXPECT_LT((P - S).norm(), kValueIterationTol * S.norm());
}

TEST(Dare, ReportsFailureForAnUnstabilizableSystem) {
  Matrix6 A = 1.5 * Matrix6::Identity();  // unstable, and B = 0 cannot help
  const Matrix63 B = Matrix63::Zero();
  Matrix6 S;
  GainMatrix K;
  const DareSummary s = SolveDare(A, B, Matrix6::Identity(), Matrix3::Identity(), {}, &S, &K);
  EXPECT_FALSE(s.converged());
  EXPECT_FALSE(s.message.empty());
}

}  // namespace
}  // namespace ltsg::control
