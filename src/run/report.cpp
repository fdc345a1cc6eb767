// SPDX-License-Identifier: MIT
#include "ltsg/run/report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>

#include "ltsg/astro/frames.hpp"
#include "ltsg/astro/orbital_elements.hpp"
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

// The paper's orbits (SPEC §2): semi-major axis and eccentricity of its Chiefs.
struct PaperOrbit {
  const char* name;
  double a_km, e;
};
constexpr PaperOrbit kPaperOrbits[] = {{"leo", 6798.281637, 0.000551},
                                       {"molniya", 26646.680769, 0.74}};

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
  const auto governors = m.at("governors").get<std::vector<std::string>>();
  // Every run's outcome from the runs table (kept whatever --retain was).
  if (fs::exists(dir / "results.h5")) {
    const io::ResultsFile all(dir / "results.h5");
    out->retain = all.info().retain;
    for (const io::ResultsRun& run : all.runs())
      out->outcomes.push_back({run.record.governor, run.record.delta_v_km_s,
                               run.record.contact_time_s, run.record.update_time_max_s,
                               run.record.success});
  }
  // A campaign kept without trajectories (--retain summary or none) gets its tables and
  // distributions, and no figure of a trajectory.
  const bool kept =
      source.results != nullptr ||
      (!governors.empty() && runs > 0 && fs::exists(io::TrajectoryPath(dir, governors.front(), 0)));
  for (const std::string& g : governors) {
    ReportInput in{g, {}};
    for (int k = 0; kept && k < runs && static_cast<int>(in.runs.size()) < max_runs; ++k) {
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
    if (kept) out->inputs.push_back(std::move(in));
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

namespace {

// Rows per bucket so that a run keeps about `max_rows` buckets.
std::size_t BucketRows(std::size_t n, int max_rows) {
  const auto m = static_cast<std::size_t>(max_rows);
  return std::max<std::size_t>(1, (n + m - 1) / m);
}

}  // namespace

std::vector<bool> ExtremeRows(const record::TrajectoryTable& table, std::size_t bucket_rows) {
  constexpr int kConstraints[] = {23, 24, 25};  // h1, h2, h3 in a table row
  const std::size_t n = table.rows();
  std::vector<bool> keep(n, false);
  for (std::size_t b = 0; b < n; b += bucket_rows) {
    const std::size_t e = std::min(n, b + bucket_rows);
    for (const int c : kConstraints) {
      std::size_t lo = n, hi = n;
      for (std::size_t i = b; i < e; ++i) {
        const double x = table.row(i)[c];
        if (std::isnan(x)) continue;
        if (lo == n || x < table.row(lo)[c]) lo = i;
        if (hi == n || x > table.row(hi)[c]) hi = i;
      }
      if (lo < n) keep[lo] = true;
      if (hi < n) keep[hi] = true;
    }
  }
  return keep;
}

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
      const std::vector<bool> extreme = ExtremeRows(table, BucketRows(n, max_rows));
      const std::size_t k = BucketRows(n, max_rows);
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
        if (i % k != 0 && i + 1 != n && !extreme[i] && !(dist < kCloser * last_kept)) continue;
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
  const bool paper = IsPaperScenario(report.scenario);
  const auto ms = [](const ReportRow& r, double s) {
    return r.counters.active_updates > 0 || s > 0 ? fmt::format("{:.3f}", 1e3 * s)
                                                  : std::string("-");
  };
  std::string s =
      "| governor | runs | successes | violations | mean update (ms) | worst update (ms) | "
      "mean delta-V (km/s) | mean contact (s) | bisections avoided |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const ReportRow& r : report.rows)
    s += fmt::format("| {}{} | {} | {} | {} | {} | {} | {:.4f} | {} | {} |\n", r.governor,
                     paper ? " (ours)" : "", r.runs, r.successes, r.counters.violations,
                     ms(r, r.mean_update_s), ms(r, r.worst_update_s), r.delta_v_mean_km_s,
                     r.contact_time_mean_s ? fmt::format("{:.0f}", *r.contact_time_mean_s) : "-",
                     r.counters.active_updates > 0
                         ? fmt::format("{:.1f} %", 100.0 * r.bisections_avoided)
                         : "-");
  const PaperTable3Row* pt = paper ? FindPaperRow(scenario, "tsg") : nullptr;
  const PaperTable3Row* pl = paper ? FindPaperRow(scenario, "ltsg") : nullptr;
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
  if (c.lane_closer_verified + c.lane_farther_verified > 0)
    s += fmt::format(
        " Candidates in lanes (learning.hybrid_lanes): {} flown closer to 0 than proposed, {} "
        "farther.",
        c.lane_closer_verified, c.lane_farther_verified);
  if (c.ladder_verified + c.ladder_rejected > 0)
    s += fmt::format(" Ladders of lanes (no change from the network): {} verified, {} rejected.",
                     c.ladder_verified, c.ladder_rejected);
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
  const auto timed = [](const ReportRow& r) {
    return r.counters.active_updates > 0 || r.mean_update_s > 0;
  };
  json table = json::array();
  for (const ReportRow& r : report.rows)
    table.push_back({{"governor", r.governor},
                     {"runs", r.runs},
                     {"successes", r.successes},
                     {"violations", r.counters.violations},
                     {"mean_update_ms", timed(r) ? json(1e3 * r.mean_update_s) : json(nullptr)},
                     {"worst_update_ms", timed(r) ? json(1e3 * r.worst_update_s) : json(nullptr)},
                     {"mean_delta_v_km_s", r.delta_v_mean_km_s},
                     {"mean_contact_time_s",
                      r.contact_time_mean_s ? json(*r.contact_time_mean_s) : json(nullptr)},
                     {"bisections_avoided",
                      r.counters.active_updates > 0 ? json(r.bisections_avoided) : json(nullptr)}});
  meta["table"] = table;
  json paper = json::array();
  for (const PaperTable3Row& p : kPaperTable3) {
    if (sc.name != p.scenario || !IsPaperScenario(sc)) continue;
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
  meta["paper_scenario"] = IsPaperScenario(sc);
  meta["retain"] = report.retain;
  meta["trajectories"] = !report.inputs.empty();
  json parameters = json::array();
  for (const auto& [name, value] : ScenarioParameters(sc)) parameters.push_back({name, value});
  meta["parameters"] = parameters;
  json outcomes = json::object();
  for (const ReportOutcome& o : report.outcomes) {
    json& g = outcomes[o.governor];
    g["delta_v_km_s"].push_back(o.delta_v_km_s);
    g["contact_time_s"].push_back(o.contact_time_s ? json(*o.contact_time_s) : json(nullptr));
    g["update_time_max_ms"].push_back(1e3 * o.update_time_max_s);
    g["success"].push_back(o.success);
  }
  meta["outcomes"] = outcomes;
  return meta.dump(1) + "\n";
}

bool IsPaperScenario(const config::Scenario& sc) {
  for (const PaperOrbit& o : kPaperOrbits)
    if (sc.name == o.name && std::abs(sc.chief.a_km - o.a_km) < 1e-6 &&
        std::abs(sc.chief.e - o.e) < 1e-9)
      return true;
  return false;
}

std::vector<std::pair<std::string, std::string>> ScenarioParameters(const config::Scenario& sc) {
  const auto deg = [](double rad) { return rad * 180.0 / std::numbers::pi; };
  const auto& c = sc.closed_loop.constraints;
  const double period_s =
      2.0 * std::numbers::pi * std::sqrt(std::pow(sc.chief.a_km, 3) / sc.closed_loop.mu_km3_s2);
  const State chief = astro::ElementsToState(sc.chief, sc.closed_loop.mu_km3_s2);
  State deputy;
  deputy << chief.head<3>() + sc.deputy_mean.dr_eci_km,
      chief.tail<3>() + sc.deputy_mean.dv_eci_km_s;
  const State vnb = astro::ToRotatingVnb(chief, deputy, sc.closed_loop.mu_km3_s2);
  std::vector<std::pair<std::string, std::string>> p = {
      {"Chief orbit",
       fmt::format("a {:.3f} km, e {:.6g}, i {:.4f} deg, RAAN {:.4f} deg, argp "
                   "{:.4f} deg, nu0 {:.4f} deg",
                   sc.chief.a_km, sc.chief.e, deg(sc.chief.i_rad), deg(sc.chief.raan_rad),
                   deg(sc.chief.argp_rad), deg(sc.chief.nu_rad))},
      {"period", fmt::format("{:.1f} s ({:.2f} h)", period_s, period_s / 3600.0)},
      {"Deputy mean start",
       fmt::format("VNB [{:.4g}, {:.4g}, {:.4g}] km, [{:.4g}, {:.4g}, {:.4g}] m/s (rotating "
                   "frame); ECI [{:.6g}, {:.6g}, {:.6g}] km",
                   vnb[0], vnb[1], vnb[2], 1e3 * vnb[3], 1e3 * vnb[4], 1e3 * vnb[5],
                   sc.deputy_mean.dr_eci_km[0], sc.deputy_mean.dr_eci_km[1],
                   sc.deputy_mean.dr_eci_km[2])},
      {"epoch", sc.epoch.empty() ? std::string("-") : sc.epoch},
      {"approach",
       fmt::format("{}, cone half-angle {:.4g} deg", ApproachName(sc), ConeHalfAngleDeg(sc))},
      {"thrust limit", fmt::format("{:.4g} m/s^2", 1e3 * c.u_max_km_s2)},
      {"soft docking", fmt::format("within {:.4g} km: |v| <= {:.4g} 1/s x d + {:.4g} m/s; contact "
                                   "radius {:.4g} m",
                                   c.g1_km, c.g2_1_s, 1e3 * c.g3_km_s, 1e3 * c.r_contact_km)},
      {"controller", fmt::format("dt {:.4g} s, LQR Q diag [{}], R diag [{}]", sc.closed_loop.dt_s,
                                 fmt::join(sc.closed_loop.gains.q_diag, ", "),
                                 fmt::join(sc.closed_loop.gains.r_diag, ", "))},
      {"governor",
       fmt::format("update every {:.4g} s, tolerance {:.4g} s, {} verification", sc.update_period_s,
                   sc.tsg.tolerance_s, governor::ToString(sc.tsg.verification))},
      {"L-TSG rule",
       sc.hybrid.lanes >= 3
           ? fmt::format("N1 = {}, N2 = {}, {} lanes with the ladder (no extrapolation)",
                         sc.hybrid.n1, sc.hybrid.n2, sc.hybrid.lanes)
           : fmt::format("N1 = {}, N2 = {}, extrapolation {}, {} lane{}", sc.hybrid.n1,
                         sc.hybrid.n2, sc.hybrid.extrapolate ? "on" : "off", sc.hybrid.lanes,
                         sc.hybrid.lanes > 1 ? "s" : "")},
      {"dispersion",
       sc.dispersion.in_vnb
           ? fmt::format("VNB sigmas [{}] km, [{}] m/s (rotating frame)",
                         fmt::join(sc.dispersion.position_sigma_vnb_km, ", "),
                         fmt::join(Vector3(1e3 * sc.dispersion.velocity_sigma_vnb_km_s), ", "))
           : fmt::format("position sigma {:.4g} x |dr|, velocity sigma {:.4g} x |dv|",
                         sc.dispersion.position_sigma_frac, sc.dispersion.velocity_sigma_frac)},
      {"mission", fmt::format("{:.4g} Chief periods", sc.mission.duration_periods)},
      {"faults", sc.has_faults() ? std::string("on (hash ") + sc.faults_hash.substr(0, 12) + ")"
                                 : std::string("none")},
  };
  return p;
}

std::string ReportMarkdown(const ReportData& r) {
  const bool campaign = r.kind == "campaign";
  const bool paper = IsPaperScenario(r.scenario);
  std::string md =
      fmt::format("# ltsg report: {} ({})\n\nSource: `{}` ({} {}), scenario hash `{}`.\n\n",
                  r.scenario.name, r.kind, r.source, campaign ? "campaign" : "mission",
                  campaign ? fmt::format("of {} runs", r.rows.empty() ? 0 : r.rows[0].runs) : "",
                  r.scenario.hash.substr(0, 16));
  md += paper ? "## Table 3 (paper §V.C): ours beside the paper's\n\n" : "## Results\n\n";
  md += Table3Markdown(r) + "\n";
  md += "Times are wall-clock per active governor update on this machine (single thread per run)" +
        std::string(paper ? "; the paper's were measured on its own hardware with its own "
                            "implementation.\n\n"
                          : ".\n\n");
  if (campaign) md += SpreadMarkdown(r) + "\n";
  md += "## Scenario\n\n| parameter | value |\n|---|---|\n";
  for (const auto& [name, value] : ScenarioParameters(r.scenario)) {
    std::string cell;  // a '|' inside a cell would end it
    for (const char ch : value) cell += ch == '|' ? std::string("\\|") : std::string(1, ch);
    md += fmt::format("| {} | {} |\n", name, cell);
  }
  md += "\n";
  if (r.inputs.empty()) {
    md += fmt::format(
        "## Figures\n\nThe campaign kept no trajectory (--retain {}): [report.html](report.html) "
        "has the distributions of every run's delta-V, contact time and worst update. Fly it "
        "with --retain full for the trajectory figures.\n",
        r.retain.empty() ? "summary" : r.retain);
    return md;
  }
  md +=
      "## Figures\n\nInteractive: [report.html](report.html) (3-D view in the VNB frame, "
      "every run, linked time histories).\n\n";
  for (const char* f :
       {"trajectories_vnb", "relative_state", "constraints", "control_and_time_shift"})
    md += fmt::format("![{}](figures/{}.png)\n\n", f, f);
  return md;
}

}  // namespace ltsg::run
