// SPDX-License-Identifier: MIT
#include "ltsg/control/zoh.hpp"

#include <gtest/gtest.h>

#include "ltsg/astro/constants.hpp"

namespace ltsg::control {
namespace {

// The series below is summed to 30 terms: for |A dt| ~ 1e-5 it converges to rounding.
constexpr double kSeriesTol = 1e-14;

TEST(Zoh, MatchesTheTaylorSeriesOfTheMatrixExponential) {
  const ContinuousSystem sys =
      LinearizeTwoBody(Vector3(6798.0, 10.0, -20.0), astro::kEarthMu_km3_s2);
  for (double dt : {0.5, 1.0, 10.0}) {
    const DiscreteSystem d = DiscretizeZoh(sys, dt);
    Matrix6 ad = Matrix6::Identity();
    Matrix63 bd = sys.B * dt;
    Matrix6 term = Matrix6::Identity();
    Matrix63 bterm = sys.B * dt;
    for (int k = 1; k < 30; ++k) {
      term = term * sys.A * dt / k;          // (A dt)^k / k!
      bterm = sys.A * bterm * dt / (k + 1);  // A^k dt^(k+1) / (k+1)! B
      ad += term;
      bd += bterm;
    }
    EXPECT_LT((d.A_d - ad).norm(), kSeriesTol * ad.norm()) << dt;
    EXPECT_LT((d.B_d - bd).norm(), kSeriesTol * std::max(1.0, bd.norm())) << dt;
  }
}

TEST(Zoh, RejectsNonPositiveStep) {
  const ContinuousSystem sys = LinearizeTwoBody(Vector3(7000, 0, 0), astro::kEarthMu_km3_s2);
  EXPECT_THROW(DiscretizeZoh(sys, 0.0), std::invalid_argument);
  EXPECT_THROW(DiscretizeZoh(sys, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace ltsg::control
