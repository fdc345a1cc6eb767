// SPDX-License-Identifier: MIT
#include "ltsg/common/statistics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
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

namespace ltsg {
namespace {

TEST(LogHistogram, QuantilesAreWithinHalfAPercentOfTheSample) {
  // Update-time-like sample: log-normal around 0.3 ms, 20,000 draws of a fixed generator.
  std::vector<double> v;
  std::uint64_t s = 12345;
  LogHistogram a, b;
  for (int i = 0; i < 20000; ++i) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = (static_cast<double>(s >> 11) + 0.5) / 9007199254740992.0;
    const double x = 3e-4 * std::exp(1.5 * (u - 0.5));
    v.push_back(x);
    (i % 2 ? a : b).Add(x);
  }
  a += b;  // merging two halves is counting the whole
  ASSERT_EQ(a.count(), 20000);
  std::sort(v.begin(), v.end());
  for (double p : {0.0, 0.5, 0.95, 0.99, 1.0}) {
    const std::size_t rank =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(p * 20000)));
    const double exact = v[rank - 1];  // nearest rank
    EXPECT_NEAR(a.Quantile(p) / exact, 1.0, 0.005) << p;
  }
}

TEST(LogHistogram, EdgesAndFileBins) {
  LogHistogram h;
  EXPECT_TRUE(std::isnan(h.Quantile(0.5)));
  h.Add(0.0);           // below the base: bin 0
  h.Add(1e12);          // beyond the last bin: the last
  h.Add(std::nan(""));  // not counted
  EXPECT_EQ(h.count(), 2);
  EXPECT_EQ(h.bins().begin()->first, 0);
  EXPECT_EQ(h.bins().rbegin()->first, LogHistogram::kBins - 1);
  LogHistogram g;
  for (const auto& [i, n] : h.bins()) g.SetBin(i, n);
  EXPECT_EQ(g.count(), 2);
  EXPECT_EQ(g.Quantile(1.0), h.Quantile(1.0));
  EXPECT_THROW(g.SetBin(LogHistogram::kBins, 1), std::invalid_argument);
  EXPECT_THROW(g.SetBin(3, -1), std::invalid_argument);
}

}  // namespace
}  // namespace ltsg
