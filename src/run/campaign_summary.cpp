// SPDX-License-Identifier: MIT
#include "ltsg/run/campaign_summary.hpp"

#include <algorithm>
#include <set>

#include "ltsg/common/statistics.hpp"

namespace ltsg::run {
namespace {

std::optional<record::Percentiles> PercentilesOf(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  return record::Percentiles{Percentile(v, 0.50), Percentile(v, 0.95), Percentile(v, 0.99),
                             Percentile(v, 1.0)};
}

record::GovernorSummary SummarizeGovernor(const std::string& g,
                                          const std::vector<record::RunRecord>& records) {
  record::GovernorSummary s;
  s.governor = g;
  double dv = 0.0, tsum = 0.0, tinf = 0.0, tver = 0.0, tbis = 0.0;
  auto worst = [](std::optional<double>* w, const std::optional<double>& v) {
    if (v && (!*w || *v > **w)) *w = v;
  };
  std::vector<double> dvs, tmeans, tmaxes, contacts;  // per run: the percentiles' samples
  LogHistogram every_update;                          // every active update of every run
  for (const record::RunRecord& r : records) {
    if (r.governor != g) continue;
    ++s.runs;
    s.successes += r.success ? 1 : 0;
    dvs.push_back(r.delta_v_km_s);
    if (r.contact_time_s) contacts.push_back(*r.contact_time_s);
    if (r.active_updates > 0 || r.lp_solves > 0) {  // a governor's active updates, or plans
      tmeans.push_back(r.update_time_mean_s);
      tmaxes.push_back(r.update_time_max_s);
    }
    s.totals += r;
    dv += r.delta_v_km_s;
    tsum += r.update_time_sum_s;
    s.update_time_max_s = std::max(s.update_time_max_s, r.update_time_max_s);
    tinf += r.inference_time_sum_s;
    tver += r.verification_time_sum_s;
    tbis += r.bisection_time_sum_s;
    every_update += r.update_time_histogram;
    worst(&s.max_h1, r.max_h1);
    worst(&s.max_h3_km_s, r.max_h3_km_s);
  }
  const double n = static_cast<double>(s.runs);
  const double active = static_cast<double>(s.totals.active_updates);
  const double bisect = static_cast<double>(s.totals.bisection_updates);
  s.success_rate = s.runs > 0 ? static_cast<double>(s.successes) / n : 0.0;
  s.failures = s.runs - s.successes;
  s.violations_total = s.totals.violations;
  s.delta_v_mean_km_s = s.runs > 0 ? dv / n : 0.0;
  // Timed updates: a shift governor's active updates or a thrust guidance's plans.
  const double timed = active + static_cast<double>(s.totals.lp_solves);
  if (timed > 0) s.update_time_mean_s = tsum / timed;
  if (!contacts.empty()) {
    double sum = 0.0;
    for (const double t : contacts) sum += t;
    s.contact_time_mean_s = sum / static_cast<double>(contacts.size());
  }
  s.contact_time_s_percentiles = PercentilesOf(contacts);
  if (active > 0) {
    s.bisections_avoided = 1.0 - bisect / active;
    s.fallback_rate = bisect / active;
    s.inference_time_mean_s = tinf / active;
    s.verification_time_mean_s = tver / active;
    s.bisection_time_mean_s = tbis / active;
  }
  s.success_rate_wilson95 = WilsonInterval(s.successes, s.runs);
  s.delta_v_km_s_percentiles = PercentilesOf(dvs);
  s.update_time_mean_s_percentiles = PercentilesOf(tmeans);
  s.update_time_max_s_percentiles = PercentilesOf(tmaxes);
  // Over every active update (1 % bins; the maximum is exact). Absent when the records hold no
  // histogram (written by an older ltsg).
  if (every_update.count() > 0 &&
      every_update.count() == s.totals.active_updates + s.totals.lp_solves)
    s.update_time_s_percentiles =
        record::Percentiles{every_update.Quantile(0.50), every_update.Quantile(0.95),
                            every_update.Quantile(0.99), s.update_time_max_s};
  return s;
}

}  // namespace

void SortRecords(std::vector<record::RunRecord>* records,
                 const std::vector<std::string>& governors) {
  std::sort(records->begin(), records->end(),
            [&](const record::RunRecord& a, const record::RunRecord& b) {
              if (a.run_index != b.run_index) return a.run_index < b.run_index;
              const auto ia = std::find(governors.begin(), governors.end(), a.governor);
              const auto ib = std::find(governors.begin(), governors.end(), b.governor);
              return ia < ib;
            });
}

record::CampaignSummary SummarizeCampaign(const config::Scenario& sc,
                                          std::uint64_t seed,
                                          int runs,
                                          const std::vector<std::string>& governors,
                                          std::vector<record::RunRecord> records) {
  SortRecords(&records, governors);
  record::CampaignSummary s;
  s.scenario = sc.name;
  s.scenario_hash = sc.hash;
  if (sc.has_faults()) s.faults_hash = sc.faults_hash;
  s.seed = seed;
  s.runs = runs;
  std::set<std::uint64_t> counted;
  for (const record::RunRecord& r : records) {
    if (counted.insert(r.run_index).second) {  // the dispersion is per run, not per governor
      s.drawn += r.draws;
      s.rejected += r.rejected;
    }
  }
  for (const std::string& g : governors) s.governors.push_back(SummarizeGovernor(g, records));
  s.results_sha256 = io::ResultsSha256(records, governors);
  return s;
}

}  // namespace ltsg::run
