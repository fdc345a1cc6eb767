// SPDX-License-Identifier: MIT
#include "ltsg/io/campaign_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>

#include "io/outcome_io.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/common/statistics.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/results_file.hpp"

namespace ltsg::io {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

}  // namespace

const char* RetainName(Retain r) {
  return r == Retain::kNone ? "none" : r == Retain::kFull ? "full" : "summary";
}

std::optional<Retain> ParseRetain(const std::string& name) {
  if (name == "none") return Retain::kNone;
  if (name == "summary") return Retain::kSummary;
  if (name == "full") return Retain::kFull;
  return std::nullopt;
}

const char* FormatName(TrajectoryFormat f) { return f == TrajectoryFormat::kCsv ? "csv" : "h5"; }

std::optional<TrajectoryFormat> ParseFormat(const std::string& name) {
  if (name == "h5") return TrajectoryFormat::kH5;
  if (name == "csv") return TrajectoryFormat::kCsv;
  return std::nullopt;
}

// Aggregates and writes results.h5, runs.csv, failures.csv and summary.json.
void WriteCampaignAggregates(const std::filesystem::path& dir,
                             const Scenario& sc,
                             std::uint64_t seed,
                             int runs,
                             const std::vector<std::string>& governors,
                             std::vector<RunRecord> records,
                             const std::string& retain,
                             const TrajectorySource& trajectories) {
  std::sort(records.begin(), records.end(), [&](const RunRecord& a, const RunRecord& b) {
    if (a.run_index != b.run_index) return a.run_index < b.run_index;
    const auto ia = std::find(governors.begin(), governors.end(), a.governor);
    const auto ib = std::find(governors.begin(), governors.end(), b.governor);
    return ia < ib;
  });
  // runs.csv: the run's identity, its outcome (sim::OutcomeFields()), its trajectory hash and
  // timings; the messages go to failures.csv.
  const internal::OutcomeSelection deterministic{sim::kInRunsCsv, false};
  const internal::OutcomeSelection wall_clock{sim::kInRunsCsv, true};
  std::string csv =
      "run_index,seed,governor,draws,rel_x_km,rel_y_km,rel_z_km,rel_vx_km_s,rel_vy_km_s,"
      "rel_vz_km_s";
  internal::AppendOutcomeCsvHeader(csv, deterministic);
  csv += ",trajectory_sha256";
  internal::AppendOutcomeCsvHeader(csv, wall_clock);
  csv += "\n";
  std::string failures = "run_index,governor,status,message\n";
  long drawn = 0, rejected = 0;
  std::set<std::uint64_t> counted;
  for (const auto& r : records) {
    csv += fmt::format("{},{},{},{}", r.run_index, r.seed, r.governor, r.draws);
    for (int i = 0; i < 6; ++i) csv += fmt::format(",{}", r.relative_eci[i]);
    internal::AppendOutcomeCsv(csv, r, deterministic);
    csv += "," + r.trajectory_sha256;
    internal::AppendOutcomeCsv(csv, r, wall_clock);
    csv += "\n";
    if (!r.success) {
      std::string msg = r.message;
      std::replace(msg.begin(), msg.end(), '"', '\'');
      failures +=
          fmt::format("{},{},{},\"{}\"\n", r.run_index, r.governor, sim::ToString(r.status), msg);
    }
    if (counted.insert(r.run_index).second) {  // the dispersion is per run, not per governor
      drawn += r.draws;
      rejected += r.rejected;
    }
  }
  json summary;
  summary["scenario"] = sc.name;
  summary["scenario_hash"] = sc.hash;
  if (sc.has_faults()) summary["faults_hash"] = sc.faults_hash;
  summary["seed"] = seed;
  summary["runs"] = runs;
  summary["drawn"] = drawn;
  summary["rejected"] = rejected;
  json govs = json::object();
  for (const auto& g : governors) {
    int n = 0, ok = 0;
    sim::MissionCounters total;
    double dv = 0.0, tsum = 0.0, tmax = 0.0, tinf = 0.0, tver = 0.0, tbis = 0.0;
    std::optional<double> worst_h1, worst_h3;  // largest constraint values over the runs
    auto worst = [](std::optional<double>* w, const std::optional<double>& v) {
      if (v && (!*w || *v > **w)) *w = v;
    };
    std::vector<double> dvs, tmeans, tmaxes;  // per run: the percentiles' samples
    LogHistogram every_update;                // every active update of every run
    for (const auto& r : records) {
      if (r.governor != g) continue;
      ++n;
      ok += r.success ? 1 : 0;
      dvs.push_back(r.delta_v_km_s);
      if (r.active_updates > 0) {
        tmeans.push_back(r.update_time_mean_s);
        tmaxes.push_back(r.update_time_max_s);
      }
      total += r;
      dv += r.delta_v_km_s;
      tsum += r.update_time_sum_s;
      tmax = std::max(tmax, r.update_time_max_s);
      tinf += r.inference_time_sum_s;
      tver += r.verification_time_sum_s;
      tbis += r.bisection_time_sum_s;
      every_update += r.update_time_histogram;
      worst(&worst_h1, r.max_h1);
      worst(&worst_h3, r.max_h3_km_s);
    }
    const double active = static_cast<double>(total.active_updates);
    const double bisect = static_cast<double>(total.bisection_updates);
    json gj = {{"runs", n},
               {"success_rate", n ? static_cast<double>(ok) / n : 0.0},
               {"failures", n - ok},
               {"violations_total", total.violations},
               {"delta_v_mean_km_s", n ? dv / n : 0.0},
               {"update_time_mean_s", active > 0 ? tsum / active : 0.0},
               {"update_time_max_s", tmax},
               {"bisections_avoided", active > 0 ? 1.0 - bisect / active : 0.0},
               {"fallback_rate", active > 0 ? bisect / active : 0.0},
               {"inference_time_mean_s", active > 0 ? tinf / active : 0.0},
               {"verification_time_mean_s", active > 0 ? tver / active : 0.0},
               {"bisection_time_mean_s", active > 0 ? tbis / active : 0.0},
               {"max_h1", worst_h1 ? json(*worst_h1) : json(nullptr)},
               {"max_h3_km_s", worst_h3 ? json(*worst_h3) : json(nullptr)}};
    for (const sim::CounterField& f : sim::CounterFields()) gj[f.name] = total.*f.member;
    // Spread (docs/campaigns.md, "Summary statistics"): over runs; update times are each run's
    // mean and worst update (wall clock, not part of results_sha256).
    const auto [wlo, whi] = WilsonInterval(ok, n);
    gj["successes"] = ok;
    gj["success_rate_wilson95"] = {wlo, whi};
    auto percentiles = [](const std::vector<double>& v) {
      if (v.empty()) return json(nullptr);
      return json{{"p50", Percentile(v, 0.50)},
                  {"p95", Percentile(v, 0.95)},
                  {"p99", Percentile(v, 0.99)},
                  {"max", Percentile(v, 1.0)}};
    };
    gj["delta_v_km_s_percentiles"] = percentiles(dvs);
    gj["update_time_mean_s_percentiles"] = percentiles(tmeans);
    gj["update_time_max_s_percentiles"] = percentiles(tmaxes);
    // Over every active update (1 % bins; the maximum is exact). Null when the records hold no
    // histogram (written by an older ltsg).
    if (every_update.count() > 0 && every_update.count() == total.active_updates) {
      gj["update_time_s_percentiles"] = {{"p50", every_update.Quantile(0.50)},
                                         {"p95", every_update.Quantile(0.95)},
                                         {"p99", every_update.Quantile(0.99)},
                                         {"max", tmax}};
    } else {
      gj["update_time_s_percentiles"] = nullptr;
    }
    govs[g] = gj;
  }
  summary["governors"] = govs;
  summary["results_sha256"] = ResultsSha256(records, governors);
  ResultsInfo info;
  info.kind = "campaign";
  info.scenario = sc.name;
  info.scenario_hash = sc.hash;
  info.seed = seed;
  info.runs = runs;
  info.governors = governors;
  info.mu_km3_s2 = sc.closed_loop.mu_km3_s2;
  info.results_sha256 = summary["results_sha256"].get<std::string>();
  info.retain = retain;
  {
    ResultsWriter h5(dir / "results.h5", info);
    for (const auto& r : records) {
      const std::optional<TrajectoryTable> t =
          trajectories ? trajectories(r) : std::optional<TrajectoryTable>();
      h5.Add(r, t ? &*t : nullptr);
    }
    h5.Commit();
  }
  WriteFileAtomic((dir / "runs.csv").string(), csv);
  WriteFileAtomic((dir / "failures.csv").string(), failures);
  WriteFileAtomic((dir / "summary.json").string(), summary.dump(2) + "\n");
}

void RemoveStaleTemporaries(const std::filesystem::path& dir) {
  if (!fs::exists(dir)) return;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.size() > 1 && name[0] == '.' &&
        name.find(".tmp.") != std::string::npos)
      fs::remove(e.path());
  }
}

}  // namespace ltsg::io
