// SPDX-License-Identifier: MIT
#include "ltsg/common/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "ltsg/common/check.hpp"

namespace ltsg {

double Percentile(std::span<const double> values, double p) {
  LTSG_CHECK_ARG(p >= 0.0 && p <= 1.0, "percentile must be in [0, 1]");
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> v(values.begin(), values.end());
  std::sort(v.begin(), v.end());
  const double h = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::pair<double, double> WilsonInterval(long successes, long n, double z) {
  LTSG_CHECK_ARG(n >= 0 && successes >= 0 && successes <= n, "need 0 <= successes <= n");
  if (n == 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n);
  const double phat = static_cast<double>(successes) / nn;
  const double z2 = z * z;
  const double centre = (phat + z2 / (2.0 * nn)) / (1.0 + z2 / nn);
  const double half =
      z / (1.0 + z2 / nn) * std::sqrt(phat * (1.0 - phat) / nn + z2 / (4.0 * nn * nn));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace ltsg
