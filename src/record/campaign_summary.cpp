// SPDX-License-Identifier: MIT
#include "ltsg/record/campaign_summary.hpp"

namespace ltsg::record {
namespace {

using G = GovernorSummary;

constexpr GovernorField kFields[] = {
    {"runs", "", &G::runs, false, "runs flown"},
    {"success_rate", "1", &G::success_rate, false, "successes / runs"},
    {"failures", "", &G::failures, false, "runs that did not succeed"},
    {"violations_total", "", &G::violations_total, false, "violating steps over every run"},
    {"delta_v_mean_km_s", "km/s", &G::delta_v_mean_km_s, false, "mean delta-V of a run"},
    {"update_time_mean_s", "s", &G::update_time_mean_s, true, "mean active update"},
    {"update_time_max_s", "s", &G::update_time_max_s, true, "worst active update"},
    {"bisections_avoided", "1", &G::bisections_avoided, false,
     "1 - bisection updates / active updates"},
    {"fallback_rate", "1", &G::fallback_rate, false, "bisection updates / active updates"},
    {"inference_time_mean_s", "s", &G::inference_time_mean_s, true,
     "in the predictor, per active update"},
    {"verification_time_mean_s", "s", &G::verification_time_mean_s, true,
     "verifying predicted shifts, per active update"},
    {"bisection_time_mean_s", "s", &G::bisection_time_mean_s, true,
     "in bisections, per active update"},
    {"contact_time_mean_s", "s", &G::contact_time_mean_s, false,
     "first soft contact, over the runs that made one"},
    {"contact_time_s_percentiles", "s", &G::contact_time_s_percentiles, false,
     "first soft contact over the runs that made one"},
    {"max_h1", "1", &G::max_h1, false, "worst line-of-sight cone value over the runs"},
    {"max_h3_km_s", "km/s", &G::max_h3_km_s, false, "worst soft-docking value over the runs"},
    {"successes", "", &G::successes, false, "runs that succeeded"},
    {"success_rate_wilson95", "1", &G::success_rate_wilson95, false,
     "95 % Wilson score interval of the success rate"},
    {"delta_v_km_s_percentiles", "km/s", &G::delta_v_km_s_percentiles, false, "delta-V over runs"},
    {"update_time_mean_s_percentiles", "s", &G::update_time_mean_s_percentiles, true,
     "each run's mean update, over runs"},
    {"update_time_max_s_percentiles", "s", &G::update_time_max_s_percentiles, true,
     "each run's worst update, over runs"},
    {"update_time_s_percentiles", "s", &G::update_time_s_percentiles, true,
     "every active update of every run"},
};

}  // namespace

const GovernorSummary* CampaignSummary::Find(std::string_view governor) const {
  for (const GovernorSummary& g : governors)
    if (g.governor == governor) return &g;
  return nullptr;
}

std::span<const GovernorField> GovernorFields() { return kFields; }

}  // namespace ltsg::record
