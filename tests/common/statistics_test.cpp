// SPDX-License-Identifier: MIT
#include "ltsg/common/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace ltsg {
namespace {

TEST(Percentile, InterpolatesBetweenOrderStatisticsAsNumpyDoes) {
  // numpy.percentile([3, 1, 4, 1, 5, 9, 2, 6], q) for q = 0, 50, 95, 99, 100
  const std::vector<double> x = {3, 1, 4, 1, 5, 9, 2, 6};
  EXPECT_DOUBLE_EQ(Percentile(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile(x, 0.5), 3.5);
  EXPECT_NEAR(Percentile(x, 0.95), 7.95, 1e-12);
  EXPECT_NEAR(Percentile(x, 0.99), 8.79, 1e-12);
  EXPECT_DOUBLE_EQ(Percentile(x, 1.0), 9.0);
  EXPECT_DOUBLE_EQ(Percentile(std::vector<double>{2.5}, 0.99), 2.5);
  EXPECT_TRUE(std::isnan(Percentile(std::vector<double>{}, 0.5)));
  EXPECT_THROW(Percentile(x, 1.5), std::invalid_argument);
}

TEST(WilsonInterval, MatchesNewcombesPublishedIntervals) {
  // Newcombe, Statistics in Medicine 17 (1998) 857, Table I, method 3 (Wilson, no correction)
  auto [lo, hi] = WilsonInterval(81, 263);
  EXPECT_NEAR(lo, 0.2553, 5e-5);
  EXPECT_NEAR(hi, 0.3662, 5e-5);
  std::tie(lo, hi) = WilsonInterval(15, 148);
  EXPECT_NEAR(lo, 0.0624, 5e-5);
  EXPECT_NEAR(hi, 0.1605, 5e-5);
  std::tie(lo, hi) = WilsonInterval(0, 20);
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_NEAR(hi, 0.1611, 5e-5);
}

TEST(WilsonInterval, IsNotDegenerateAtAllSuccesses) {
  const auto [lo, hi] = WilsonInterval(100, 100);
  EXPECT_NEAR(lo, 0.9630, 5e-5);  // 100 of 100 does not prove 100 %
  EXPECT_DOUBLE_EQ(hi, 1.0);
  const auto [lo0, hi0] = WilsonInterval(0, 0);
  EXPECT_EQ(lo0, 0.0);
  EXPECT_EQ(hi0, 1.0);
  EXPECT_THROW(WilsonInterval(3, 2), std::invalid_argument);
}

}  // namespace
}  // namespace ltsg
