// SPDX-License-Identifier: MIT
// Campaign statistics (docs/campaigns.md, "Summary statistics"): percentiles of a sample and
// the Wilson score interval of a success rate.
#pragma once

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

}  // namespace ltsg
