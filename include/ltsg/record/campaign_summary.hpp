// SPDX-License-Identifier: MIT
// A campaign's summary as a type (docs/campaigns.md, "Summary statistics"): per governor, rates,
// the Wilson interval, means, percentiles and the counters' totals, and the table of its
// fields. run::SummarizeCampaign computes it; io writes and reads it (summary.json) through the
// table, so the apps, the report and Python read members, never JSON keys.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "ltsg/sim/mission_counters.hpp"

namespace ltsg::record {

/// Percentiles over runs (or over every update): p50, p95, p99 and the maximum.
struct Percentiles {
  double p50 = 0.0, p95 = 0.0, p99 = 0.0, max = 0.0;
};

/// One governor's runs of a campaign. Means and rates are 0 when there is nothing to average
/// (no run, no active update); worst values and percentiles are absent then.
struct GovernorSummary {
  std::string governor;
  long runs = 0;
  long successes = 0;
  double success_rate = 0.0;
  std::pair<double, double> success_rate_wilson95{0.0, 1.0};  ///< 95 % score interval
  long failures = 0;
  long violations_total = 0;
  double delta_v_mean_km_s = 0.0;
  double update_time_mean_s = 0.0;  ///< over every active update (wall clock)
  double update_time_max_s = 0.0;
  double bisections_avoided = 0.0;  ///< 1 - bisection updates / active updates
  double fallback_rate = 0.0;       ///< bisection updates / active updates
  double inference_time_mean_s = 0.0;
  double verification_time_mean_s = 0.0;
  double bisection_time_mean_s = 0.0;
  /// Over the runs that made contact (MissionOutcome::contact_time_s); 0 and absent when none.
  double contact_time_mean_s = 0.0;
  std::optional<Percentiles> contact_time_s_percentiles;
  std::optional<double> max_h1;  ///< worst over the runs
  std::optional<double> max_h3_km_s;
  sim::MissionCounters totals;  ///< summed (maxima: the largest) over the runs
  std::optional<Percentiles> delta_v_km_s_percentiles;        ///< over runs
  std::optional<Percentiles> update_time_mean_s_percentiles;  ///< each run's mean update
  std::optional<Percentiles> update_time_max_s_percentiles;   ///< each run's worst update
  /// Over every active update (1 % bins, exact maximum); absent when the records hold no
  /// histogram (an older ltsg).
  std::optional<Percentiles> update_time_s_percentiles;
};

struct CampaignSummary {
  std::string scenario;
  std::string scenario_hash;
  std::optional<std::string> faults_hash;
  std::uint64_t seed = 0;
  long runs = 0;
  long drawn = 0;                          ///< dispersion draws over the runs
  long rejected = 0;                       ///< draws refused by the feasibility filter
  std::vector<GovernorSummary> governors;  ///< in the campaign's order
  std::string results_sha256;
  /// The summary of `governor`, or null.
  const GovernorSummary* Find(std::string_view governor) const;
};

/// A member of GovernorSummary, by type.
using GovernorMember = std::variant<long GovernorSummary::*,
                                    double GovernorSummary::*,
                                    std::optional<double> GovernorSummary::*,
                                    std::pair<double, double> GovernorSummary::*,
                                    std::optional<Percentiles> GovernorSummary::*>;

/// One per-governor field of summary.json. The counters' totals follow these, named as
/// sim::CounterFields() names them.
struct GovernorField {
  std::string_view name;
  std::string_view unit;  ///< "1", "km/s", "s", "" (a count)
  GovernorMember member;
  bool wall_clock;  ///< a timing (not reproducible)
  std::string_view description;
};
std::span<const GovernorField> GovernorFields();

}  // namespace ltsg::record
