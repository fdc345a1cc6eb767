// SPDX-License-Identifier: MIT
#include "ltsg/common/random.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ltsg::sim {
namespace {

TEST(Random, StreamsAreReproducibleAndDistinct) {
  Random a(42, 7), b(42, 7), c(42, 8), d(43, 7);
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = a.NextU64();
    EXPECT_EQ(x, b.NextU64());
    EXPECT_NE(x, c.NextU64());
    EXPECT_NE(x, d.NextU64());
  }
}

TEST(Random, NormalHasUnitMomentsWithinSamplingError) {
  Random rng(1, 0);
  const int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = rng.Normal();
    sum += z;
    sum2 += z * z;
    sum4 += z * z * z * z;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // 5 sigma of the estimators: sd(mean) = 1/sqrt(n), sd(var) = sqrt(2/n), sd(m4) = sqrt(96/n).
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
}

TEST(Random, UniformIsInTheUnitInterval) {
  Random rng(5, 5);
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.Uniform();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

}  // namespace
}  // namespace ltsg::sim
