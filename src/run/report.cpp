// SPDX-License-Identifier: MIT
#include "ltsg/run/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>

#include "ltsg/astro/frames.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/io/results_file.hpp"
#include "ltsg/io/run_record.hpp"
#include "run/json_file.hpp"

namespace ltsg::run {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

// Paper Table 3 (its §V.C) and, for the L-TSG, the bisections avoided of its conclusion.
constexpr PaperTable3Row kPaperTable3[] = {
    {"leo", "tsg", 0.1476, 0.2057, 1.2939, std::nullopt},
    {"leo", "ltsg", 0.0233, 0.0328, 2.2477, 0.954},
    {"molniya", "tsg", 0.0852, 0.1665, 0.3558, std::nullopt},
    {"molniya", "ltsg", 0.0256, 0.0323, 0.9889, 0.951},
};

std::string InferenceOf(const std::string& precision, const std::string& isa) {
  return precision.empty() ? "" : precision + ", " + isa;
}

// The plotted runs: from results.h5 when it holds the trajectories, else from the CSVs of an
// older or --format csv run, each checked against its record (as inspect and --resume check).
struct RunSource {
  std::shared_ptr<const io::ResultsFile> results;

  explicit RunSource(const fs::path& dir) {
    if (fs::exists(dir / "results.h5")) {
      results = std::make_shared<const io::ResultsFile>(dir / "results.h5");
      if (results->info().retain != "full") results.reset();
    }
  }
  std::optional<ReportRun> FromResults(const std::string& g, long k) const {
    const long i = results ? results->Find(g, static_cast<std::uint64_t>(k)) : -1;
    if (i < 0) return std::nullopt;
    const io::ResultsRun& run = results->runs()[static_cast<std::size_t>(i)];
    return ReportRun{k, sim::ToString(run.record.status),
                     [r = results, i]() { return r->Trajectory(static_cast<std::size_t>(i)); }};
  }
  static ReportRun FromCsv(const fs::path& p,
                           long k,
                           const std::string& status,
                           const std::optional<record::RunRecord>& record = std::nullopt) {
    return ReportRun{k, status, [p, record]() {
                       record::TrajectoryTable t = io::ReadTrajectoryCsv(p.string());
                       return record ? io::CheckedTrajectory(std::move(t), *record, p.string()) : t;
                     }};
  }
};

ReportRow RowOf(const record::GovernorSummary& g, const std::string& inference) {
  ReportRow r;
  r.governor = g.governor;
  r.runs = g.runs;
  r.successes = g.successes;
  r.counters = g.totals;
  r.mean_update_s = g.update_time_mean_s;
  r.worst_update_s = g.update_time_max_s;
  r.delta_v_mean_km_s = g.delta_v_mean_km_s;
  r.bisections_avoided = g.bisections_avoided;
  if (g.contact_time_s_percentiles) r.contact_time_mean_s = g.contact_time_mean_s;
  r.inference_s = g.inference_time_mean_s;
  r.verification_s = g.verification_time_mean_s;
  r.bisection_s = g.bisection_time_mean_s;
  r.inference = inference;
  return r;
}

ReportRow RowOf(const io::MissionSummary& s) {
  const sim::MissionOutcome& o = s.outcome;
  ReportRow r;
  r.governor = s.label.governor;
  r.runs = 1;
  r.successes = o.success ? 1 : 0;
  r.counters = o;
  r.mean_update_s = o.update_time_mean_s;
  r.worst_update_s = o.update_time_max_s;
  r.delta_v_mean_km_s = o.delta_v_km_s;
  r.bisections_avoided = o.bisections_avoided();
  r.contact_time_mean_s = o.contact_time_s;
  r.inference = InferenceOf(s.inference_precision, s.inference_isa);
  const double active = static_cast<double>(o.active_updates);
  if (active > 0) {
    r.inference_s = o.inference_time_sum_s / active;
    r.verification_s = o.verification_time_sum_s / active;
    r.bisection_s = o.bisection_time_sum_s / active;
  }
  return r;
}

void ReadCampaign(const fs::path& dir, int max_runs, ReportData* out) {
  out->kind = "campaign";
  const json m = internal::ReadJsonFile(dir / "manifest.json");
  const record::CampaignSummary s = io::ReadCampaignSummary((dir / "summary.json").string());
  const std::string scenario_toml = (dir / "config.resolved.toml").string();
  out->scenario = config::ParseScenario(io::ReadTextFile(scenario_toml), scenario_toml);
  const RunSource source(dir);
  const std::string inference =
      m.contains("inference_precision")
          ? InferenceOf(m.value("inference_precision", ""), m.value("inference_isa", ""))
          : "";
  const int runs = m.at("runs").get<int>();
  for (const std::string& g : m.at("governors").get<std::vector<std::string>>()) {
    ReportInput in{g, {}};
    for (int k = 0; k < runs && static_cast<int>(in.runs.size()) < max_runs; ++k) {
      if (std::optional<ReportRun> r = source.FromResults(g, k)) {
        in.runs.push_back(std::move(*r));
        continue;
      }
      const fs::path p = io::TrajectoryPath(dir, g, static_cast<std::uint64_t>(k));
      if (!fs::exists(p))
        throw InputError((dir / "results.h5").string(), fmt::format("run {} ({})", k, g),
                         "no trajectory kept: run the campaign with --retain full");
      const record::RunRecord record =
          io::ReadRunRecord(io::RecordPath(dir, g, static_cast<std::uint64_t>(k)).string());
      in.runs.push_back(RunSource::FromCsv(p, k, sim::ToString(record.status), record));
    }
    out->inputs.push_back(std::move(in));
    const record::GovernorSummary* gs = s.Find(g);
    if (gs == nullptr)
      throw InputError((dir / "summary.json").string(), "governors." + g, "missing");
    out->spread.push_back(*gs);
    out->summaries_json.push_back(io::GovernorSummaryJson(*gs));
    out->rows.push_back(RowOf(*gs, inference));
  }
}

// A comparison (OUT/<governor>/) or a single mission (OUT/ itself), never both: files of an
// older single-governor run in OUT/ are ignored when governor subdirectories exist.
void ReadMissions(const fs::path& dir, const std::string& source_name, ReportData* out) {
  out->kind = "mission";
  std::vector<fs::path> subdirs;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && fs::exists(e.path() / "trajectory.csv") &&
        fs::exists(e.path() / "summary.json"))
      subdirs.push_back(e.path());
  std::sort(subdirs.begin(), subdirs.end());
  if (subdirs.empty() && fs::exists(dir / "trajectory.csv")) subdirs.push_back(dir);
  if (subdirs.empty())
    throw InputError(source_name, "",
                     "neither a campaign (manifest.json) nor a simulate output (trajectory.csv)");
  const RunSource source(dir);
  std::string scenario_toml;
  for (const fs::path& sd : subdirs) {
    const io::MissionSummary s = io::ReadMissionSummary((sd / "summary.json").string());
    const std::string& g = s.label.governor;
    const long k = static_cast<long>(s.label.run_index.value_or(0));
    std::optional<ReportRun> run = source.FromResults(g, k);
    if (!run) run = RunSource::FromCsv(sd / "trajectory.csv", k, sim::ToString(s.outcome.status));
    out->inputs.push_back({g, {std::move(*run)}});
    out->summaries_json.push_back(s.text);
    out->rows.push_back(RowOf(s));
    scenario_toml = (sd / "config.resolved.toml").string();
  }
  out->scenario = config::ParseScenario(io::ReadTextFile(scenario_toml), scenario_toml);
}

const ReportRow* FindRow(const ReportData& r, const char* governor) {
  for (const ReportRow& row : r.rows)
    if (row.governor == governor) return &row;
  return nullptr;
}

// Closer by this factor than the last kept row: kept (about 77 rows per decade of distance).
constexpr double kCloser = 0.97;

}  // namespace

void WriteReportData(const std::vector<ReportInput>& inputs,
                     const std::string& out_dir,
                     int max_rows) {
  std::filesystem::create_directories(out_dir);
  for (const ReportInput& in : inputs) {
    fmt::memory_buffer out;
    fmt::format_to(std::back_inserter(out),
                   "run,t_s,v_km,n_km,b_km,dist_chief_km,speed_chief_km_s,dist_target_km,"
                   "speed_target_km_s,u_km_s2,t_back_s,h1,h2_km_s2,h3_km_s\n");
    for (const ReportRun& run : in.runs) {
      const record::TrajectoryTable table = run.load();
      const std::size_t n = table.rows();
      const std::size_t k = std::max<std::size_t>(
          1, (n + static_cast<std::size_t>(max_rows) - 1) / static_cast<std::size_t>(max_rows));
      double last_kept = INFINITY;
      for (std::size_t i = 0; i < n; ++i) {
        const double* v = table.row(i);
        State c, d, t;
        for (int j = 0; j < 6; ++j) {
          c[j] = v[1 + j];
          d[j] = v[7 + j];
          t[j] = v[13 + j];
        }
        const double dist = (Position(d) - Position(c)).norm();
        if (i % k != 0 && i + 1 != n && !(dist < kCloser * last_kept)) continue;
        last_kept = dist;
        const State rel = astro::RelativeStateVnb(c, d);
        const double u = std::sqrt(v[19] * v[19] + v[20] * v[20] + v[21] * v[21]);
        fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                       run.run_index, v[0], rel[0], rel[1], rel[2], dist,
                       (Velocity(d) - Velocity(c)).norm(), (Position(d) - Position(t)).norm(),
                       (Velocity(d) - Velocity(t)).norm(), u, v[22], v[23], v[24], v[25]);
      }
    }
    io::WriteFileAtomic((std::filesystem::path(out_dir) / (in.governor + ".csv")).string(),
                        std::string_view(out.data(), out.size()));
  }
}

std::span<const PaperTable3Row> PaperTable3() { return kPaperTable3; }

const PaperTable3Row* FindPaperRow(const std::string& scenario, const std::string& governor) {
  for (const PaperTable3Row& r : kPaperTable3)
    if (scenario == r.scenario && governor == r.governor) return &r;
  return nullptr;
}

std::string ApproachName(const config::Scenario& sc) {
  return constraints::ToString(sc.closed_loop.constraints.approach);
}

double ConeHalfAngleDeg(const config::Scenario& sc) {
  return sc.closed_loop.constraints.cone_half_angle_rad * 180.0 / std::numbers::pi;
}

ReportData BuildReport(const fs::path& dir, const std::string& source, int max_runs) {
  ReportData r;
  r.source = source;
  if (fs::exists(dir / "manifest.json") &&
      internal::ReadJsonFile(dir / "manifest.json").value("kind", "") == "campaign") {
    ReadCampaign(dir, max_runs, &r);
  } else {
    ReadMissions(dir, source, &r);
  }
  return r;
}

std::string Table3Markdown(const ReportData& report) {
  const std::string& scenario = report.scenario.name;
  std::string s =
      "| governor | runs | successes | violations | mean update (ms) | worst update (ms) | "
      "mean delta-V (km/s) | mean contact (s) | bisections avoided |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const ReportRow& r : report.rows)
    s += fmt::format("| {} (ours) | {} | {} | {} | {:.3f} | {:.3f} | {:.4f} | {} | {} |\n",
                     r.governor, r.runs, r.successes, r.counters.violations, 1e3 * r.mean_update_s,
                     1e3 * r.worst_update_s, r.delta_v_mean_km_s,
                     r.contact_time_mean_s ? fmt::format("{:.0f}", *r.contact_time_mean_s) : "-",
                     r.counters.active_updates > 0
                         ? fmt::format("{:.1f} %", 100.0 * r.bisections_avoided)
                         : "-");
  const PaperTable3Row* pt = FindPaperRow(scenario, "tsg");
  const PaperTable3Row* pl = FindPaperRow(scenario, "ltsg");
  if (pt != nullptr && pl != nullptr) {
    s += fmt::format("| TSG (paper) | 100 | 100 | 0 | {:.1f} | {:.1f} | {:.4f} | - | 0 % |\n",
                     1e3 * pt->mean_update_s, 1e3 * pt->worst_update_s, pt->delta_v_mean_km_s);
    s +=
        fmt::format("| L-TSG (paper) | 100 | 100 | 0 | {:.1f} | {:.1f} | {:.4f} | - | {:.1f} % |\n",
                    1e3 * pl->mean_update_s, 1e3 * pl->worst_update_s, pl->delta_v_mean_km_s,
                    100.0 * pl->bisections_avoided.value_or(0.0));
  }
  const ReportRow* t = FindRow(report, "tsg");
  const ReportRow* l = FindRow(report, "ltsg");
  if (t == nullptr || l == nullptr || l->mean_update_s <= 0) return s;
  s += fmt::format("\nTSG / L-TSG mean update time: **{:.2f}x** here",
                   t->mean_update_s / l->mean_update_s);
  if (pt != nullptr && pl != nullptr)
    s += fmt::format(" (paper {:.1f}x)", pt->mean_update_s / pl->mean_update_s);
  s += fmt::format("; worst case {:.2f}x. L-TSG delta-V is {:+.0f} % of the TSG's",
                   t->worst_update_s / l->worst_update_s,
                   100.0 * (l->delta_v_mean_km_s / t->delta_v_mean_km_s - 1.0));
  if (pt != nullptr && pl != nullptr)
    s += fmt::format(" (paper {:+.0f} %)",
                     100.0 * (pl->delta_v_mean_km_s / pt->delta_v_mean_km_s - 1.0));
  const sim::MissionCounters& c = l->counters;
  s += ".\n\nL-TSG time per active update: ";
  s += fmt::format(
      "inference {:.3f} ms{}, verification of predicted (and extrapolated) shifts "
      "{:.3f} ms, bisection fallbacks {:.3f} ms. Predicted shifts: {} verified, {} "
      "rejected, {} unchanged, {} held (window filling) over {} active updates, {} "
      "bisections.",
      1e3 * l->inference_s, l->inference.empty() ? "" : " (" + l->inference + ")",
      1e3 * l->verification_s, 1e3 * l->bisection_s, c.learned_verified, c.learned_rejected,
      c.learned_unchanged, c.learned_held, c.active_updates, c.bisection_updates);
  if (c.extrapolated_verified + c.extrapolated_rejected > 0)
    s += fmt::format(
        " Extrapolated shifts (learning.hybrid_extrapolate): {} verified, {} "
        "rejected.",
        c.extrapolated_verified, c.extrapolated_rejected);
  return s + "\n";
}

// Campaign spread (docs/campaigns.md, "Summary statistics"): Wilson 95 % interval of the
// success rate, percentiles of delta-V over runs, of the update time over every update, and of
// each run's worst update over runs.
std::string SpreadMarkdown(const ReportData& report) {
  if (report.kind != "campaign") return "";
  std::string s =
      "## Spread over runs\n\n| governor | success rate (Wilson 95 %) | delta-V p50 / p95 / p99 / "
      "max (km/s) | update p50 / p95 / p99 / max, every update (ms) | worst update of a run p50 / "
      "p95 / p99 / max (ms) |\n|---|---|---|---|---|\n";
  auto pct = [](const std::optional<record::Percentiles>& p, double scale, const char* f) {
    if (!p) return std::string("-");
    return fmt::format(fmt::runtime(fmt::format("{{:{0}}} / {{:{0}}} / {{:{0}}} / {{:{0}}}", f)),
                       scale * p->p50, scale * p->p95, scale * p->p99, scale * p->max);
  };
  for (const record::GovernorSummary& g : report.spread)
    s += fmt::format("| {} | {}/{} [{:.3f}, {:.3f}] | {} | {} | {} |\n", g.governor, g.successes,
                     g.runs, g.success_rate_wilson95.first, g.success_rate_wilson95.second,
                     pct(g.delta_v_km_s_percentiles, 1.0, ".4f"),
                     pct(g.update_time_s_percentiles, 1e3, ".3f"),
                     pct(g.update_time_max_s_percentiles, 1e3, ".3f"));
  return s;
}

std::string ReportJson(const ReportData& report) {
  const config::Scenario& sc = report.scenario;
  json summaries = json::object();
  for (std::size_t i = 0; i < report.rows.size(); ++i)
    summaries[report.rows[i].governor] = json::parse(report.summaries_json[i]);
  json meta = {{"scenario", sc.name},
               {"scenario_hash", sc.hash},
               {"kind", report.kind},
               {"source", report.source},
               {"cone_half_angle_deg", ConeHalfAngleDeg(sc)},
               {"approach", ApproachName(sc)},
               {"summaries", summaries}};
  json table = json::array();
  for (const ReportRow& r : report.rows)
    table.push_back({{"governor", r.governor},
                     {"runs", r.runs},
                     {"successes", r.successes},
                     {"violations", r.counters.violations},
                     {"mean_update_ms", 1e3 * r.mean_update_s},
                     {"worst_update_ms", 1e3 * r.worst_update_s},
                     {"mean_delta_v_km_s", r.delta_v_mean_km_s},
                     {"mean_contact_time_s",
                      r.contact_time_mean_s ? json(*r.contact_time_mean_s) : json(nullptr)},
                     {"bisections_avoided",
                      r.counters.active_updates > 0 ? json(r.bisections_avoided) : json(nullptr)}});
  meta["table"] = table;
  json paper = json::array();
  for (const PaperTable3Row& p : kPaperTable3) {
    if (sc.name != p.scenario) continue;
    json row = {{"governor", p.governor},
                {"mean_update_ms", 1e3 * p.mean_update_s},
                {"worst_update_ms", 1e3 * p.worst_update_s},
                {"mean_delta_v_km_s", p.delta_v_mean_km_s}};
    if (p.bisections_avoided) row["bisections_avoided"] = *p.bisections_avoided;
    paper.push_back(row);
  }
  if (!paper.empty()) meta["paper"] = paper;
  json runs_meta = json::object();
  for (const auto& in : report.inputs) {
    json list = json::array();
    for (const auto& r : in.runs) list.push_back({{"run", r.run_index}, {"status", r.status}});
    runs_meta[in.governor] = list;
  }
  meta["runs"] = runs_meta;
  meta["table3_markdown"] = Table3Markdown(report);
  return meta.dump(1) + "\n";
}

}  // namespace ltsg::run
