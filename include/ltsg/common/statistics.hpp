// SPDX-License-Identifier: MIT
// Campaign statistics (docs/campaigns.md, "Summary statistics"): percentiles of a sample and
// the Wilson score interval of a success rate.
#pragma once

#include <map>
#include <span>
#include <utility>

namespace ltsg {

/// The p-quantile (0 <= p <= 1) of `values` by linear interpolation between order statistics
/// (Hyndman-Fan type 7, numpy's default). `values` need not be sorted; NaN if empty.
double Percentile(std::span<const double> values, double p);

/// The Wilson score interval of `successes` out of `n` at normal quantile z (1.959964: 95 %).
/// Returns {0, 1} when n = 0. Unlike the normal approximation it stays within [0, 1] and is
/// not degenerate at 0 or n successes (99 of 100: [0.9455, 0.9982]).
std::pair<double, double> WilsonInterval(long successes, long n, double z = 1.959963984540054);

/// Counts of positive durations in log-spaced bins, mergeable across runs, for percentiles over
/// every update of a campaign (docs/campaigns.md, "Summary statistics"). Bin i holds
/// [kBase * kRatio^i, kBase * kRatio^(i+1)) s; durations below kBase fall in bin 0, above the
/// last bin (about 9.6e5 s) in the last. A quantile is a bin's geometric centre: within 0.5 % of
/// the exact sample quantile.
class LogHistogram {
 public:
  static constexpr double kBase = 1e-7;   ///< s
  static constexpr double kRatio = 1.01;  ///< bin width: 1 %
  static constexpr int kBins = 3000;

  void Add(double duration_s, long count = 1);
  LogHistogram& operator+=(const LogHistogram& other);
  long count() const { return count_; }
  /// Nearest-rank p-quantile (0 <= p <= 1) of the counted durations; NaN when empty.
  double Quantile(double p) const;
  /// Non-empty bins: index -> count (for files).
  const std::map<int, long>& bins() const { return bins_; }
  /// Sets a bin read from a file. Throws std::invalid_argument for an index outside
  /// [0, kBins) or a negative count.
  void SetBin(int index, long count);

 private:
  std::map<int, long> bins_;
  long count_ = 0;
};

}  // namespace ltsg
