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

void LogHistogram::Add(double duration_s, long count) {
  LTSG_CHECK_ARG(count >= 0, "count must be >= 0");
  if (count == 0 || std::isnan(duration_s)) return;
  const double x = duration_s <= kBase ? 0.0 : std::log(duration_s / kBase) / std::log(kRatio);
  const int i = static_cast<int>(std::min<double>(kBins - 1, std::floor(x)));
  bins_[i] += count;
  count_ += count;
}

LogHistogram& LogHistogram::operator+=(const LogHistogram& other) {
  for (const auto& [i, n] : other.bins_) bins_[i] += n;
  count_ += other.count_;
  return *this;
}

double LogHistogram::Quantile(double p) const {
  LTSG_CHECK_ARG(p >= 0.0 && p <= 1.0, "quantile must be in [0, 1]");
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  // Nearest rank: the ceil(p n)-th smallest sample (the smallest for p = 0).
  const long rank = std::max(1L, static_cast<long>(std::ceil(p * static_cast<double>(count_))));
  long seen = 0;
  int bin = bins_.rbegin()->first;
  for (const auto& [i, n] : bins_) {
    seen += n;
    if (seen >= rank) {
      bin = i;
      break;
    }
  }
  return kBase * std::pow(kRatio, static_cast<double>(bin) + 0.5);
}

void LogHistogram::SetBin(int index, long count) {
  LTSG_CHECK_ARG(index >= 0 && index < kBins, "histogram bin outside [0, kBins)");
  LTSG_CHECK_ARG(count >= 0, "histogram count must be >= 0");
  count_ += count - (bins_.count(index) ? bins_[index] : 0);
  if (count == 0) {
    bins_.erase(index);
  } else {
    bins_[index] = count;
  }
}

}  // namespace ltsg
