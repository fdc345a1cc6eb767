// SPDX-License-Identifier: MIT
// ltsg report: figures (paper figures 6 to 13) and report.md (Table 3 beside the paper's) of a
// campaign flown with --retain full, or of a `simulate --governor ltsg,tsg` output directory.
#include <fmt/core.h>
#include <fmt/ranges.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/campaign_files.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/output_lock.hpp"
#include "ltsg/io/output_path.hpp"
#include "ltsg/io/report_data.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/io/results_file.hpp"
#include "ltsg/io/scenario_config.hpp"

namespace ltsg::apps {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string ReadText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) throw InputError(p.string(), "", "cannot be opened");
  return std::string(std::istreambuf_iterator<char>(f), {});
}

json ReadJson(const fs::path& p) {
  try {
    return json::parse(ReadText(p));
  } catch (const json::exception& e) {
    throw InputError(p.string(), "", std::string("not valid JSON: ") + e.what());
  }
}

// SPEC §7, paper Table 3: mean and worst update time (s), mean delta-V (km/s).
struct PaperRow {
  double mean_s, worst_s, dv;
};
bool PaperRows(const std::string& scenario, PaperRow* tsg, PaperRow* ltsg) {
  if (scenario == "leo") {
    *tsg = {0.1476, 0.2057, 1.2939};
    *ltsg = {0.0233, 0.0328, 2.2477};
    return true;
  }
  if (scenario == "molniya") {
    *tsg = {0.0852, 0.1665, 0.3558};
    *ltsg = {0.0256, 0.0323, 0.9889};
    return true;
  }
  return false;
}

struct Row {
  std::string governor;
  int runs = 0, successes = 0;
  double mean_s = 0, worst_s = 0, dv = 0, avoided = 0, inference_s = 0, verification_s = 0,
         bisection_s = 0;
  sim::MissionCounters c;  ///< summed over the runs
  std::string inference;   ///< "single, avx512": how the network ran ("" when not recorded)
};

// "single, avx512" from an object recording inference_precision and inference_isa ("" if not).
std::string InferenceOf(const json& j) {
  if (!j.is_object() || !j.contains("inference_precision")) return "";
  return j.value("inference_precision", "") + ", " + j.value("inference_isa", "");
}

std::string Table(const std::string& scenario, const std::vector<Row>& rows) {
  std::string s =
      "| governor | runs | successes | violations | mean update (ms) | worst update (ms) | "
      "mean delta-V (km/s) | bisections avoided |\n|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows)
    s += fmt::format("| {} (ours) | {} | {} | {} | {:.3f} | {:.3f} | {:.4f} | {:.1f} % |\n",
                     r.governor, r.runs, r.successes, r.c.violations, 1e3 * r.mean_s,
                     1e3 * r.worst_s, r.dv, 100.0 * r.avoided);
  PaperRow pt{}, pl{};
  if (PaperRows(scenario, &pt, &pl)) {
    s += fmt::format("| TSG (paper) | 100 | 100 | 0 | {:.1f} | {:.1f} | {:.4f} | 0 % |\n",
                     1e3 * pt.mean_s, 1e3 * pt.worst_s, pt.dv);
    s += fmt::format("| L-TSG (paper) | 100 | 100 | 0 | {:.1f} | {:.1f} | {:.4f} | {} |\n",
                     1e3 * pl.mean_s, 1e3 * pl.worst_s, pl.dv,
                     scenario == "leo" ? "95.4 %" : "95.1 %");
  }
  const Row* t = nullptr;
  const Row* l = nullptr;
  for (const Row& r : rows) {
    if (r.governor == "tsg") t = &r;
    if (r.governor == "ltsg") l = &r;
  }
  if (t != nullptr && l != nullptr && l->mean_s > 0) {
    s += fmt::format("\nTSG / L-TSG mean update time: **{:.2f}x** here", t->mean_s / l->mean_s);
    if (PaperRows(scenario, &pt, &pl)) s += fmt::format(" (paper {:.1f}x)", pt.mean_s / pl.mean_s);
    s += fmt::format("; worst case {:.2f}x. L-TSG delta-V is {:+.0f} % of the TSG's",
                     t->worst_s / l->worst_s, 100.0 * (l->dv / t->dv - 1.0));
    if (PaperRows(scenario, &pt, &pl))
      s += fmt::format(" (paper {:+.0f} %)", 100.0 * (pl.dv / pt.dv - 1.0));
    s += ".\n\nL-TSG time per active update: ";
    s += fmt::format(
        "inference {:.3f} ms{}, verification of predicted (and extrapolated) shifts "
        "{:.3f} ms, bisection fallbacks {:.3f} ms. Predicted shifts: {} verified, {} "
        "rejected, {} unchanged, {} held (window filling) over {} active updates, {} "
        "bisections.",
        1e3 * l->inference_s, l->inference.empty() ? "" : " (" + l->inference + ")",
        1e3 * l->verification_s, 1e3 * l->bisection_s, l->c.learned_verified, l->c.learned_rejected,
        l->c.learned_unchanged, l->c.learned_held, l->c.active_updates, l->c.bisection_updates);
    if (l->c.extrapolated_verified + l->c.extrapolated_rejected > 0) {
      s += fmt::format(
          " Extrapolated shifts (learning.hybrid_extrapolate): {} verified, {} "
          "rejected.",
          l->c.extrapolated_verified, l->c.extrapolated_rejected);
    }
    s += "\n";
  }
  return s;
}

}  // namespace

namespace {

// A script of the report: $LTSG_SCRIPTS_DIR, else share/ltsg/scripts of the installed tree
// beside this program (bin/../share), else the source tree this program was built from.
std::string ReportScript(const char* name = "report_figures.py") {
  const char* env = std::getenv("LTSG_SCRIPTS_DIR");
  if (env != nullptr) return (fs::path(env) / name).string();
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = self.parent_path() / ".." / "share" / "ltsg" / "scripts" / name;
    if (fs::is_regular_file(installed, ec)) return installed.lexically_normal().string();
  }
  return (fs::path(LTSG_SCRIPTS_DIR) / name).string();
}

std::vector<std::string> GovernorNames(const std::vector<io::ReportInput>& inputs) {
  std::vector<std::string> v;
  v.reserve(inputs.size());
  for (const auto& in : inputs) v.push_back(in.governor);
  return v;
}

// Campaign spread (docs/campaigns.md, "Summary statistics"): Wilson 95 % interval of the
// success rate, percentiles of delta-V over runs, of the update time over every update, and of
// each run's worst update over runs.
std::string Spread(const json& summaries) {
  std::string s =
      "## Spread over runs\n\n| governor | success rate (Wilson 95 %) | delta-V p50 / p95 / p99 / "
      "max (km/s) | update p50 / p95 / p99 / max, every update (ms) | worst update of a run p50 / "
      "p95 / p99 / max (ms) |\n|---|---|---|---|---|\n";
  auto pct = [](const json& p, double scale, const char* f) -> std::string {
    if (!p.is_object()) return "-";
    return fmt::format(fmt::runtime(fmt::format("{{:{0}}} / {{:{0}}} / {{:{0}}} / {{:{0}}}", f)),
                       scale * p.value("p50", 0.0), scale * p.value("p95", 0.0),
                       scale * p.value("p99", 0.0), scale * p.value("max", 0.0));
  };
  for (const auto& [g, gj] : summaries.items()) {
    const json w = gj.value("success_rate_wilson95", json::array({0.0, 0.0}));
    s +=
        fmt::format("| {} | {}/{} [{:.3f}, {:.3f}] | {} | {} | {} |\n", g, gj.value("successes", 0),
                    gj.value("runs", 0), w[0].get<double>(), w[1].get<double>(),
                    pct(gj.value("delta_v_km_s_percentiles", json()), 1.0, ".4f"),
                    pct(gj.value("update_time_s_percentiles", json()), 1e3, ".3f"),
                    pct(gj.value("update_time_max_s_percentiles", json()), 1e3, ".3f"));
  }
  return s;
}

// The interpreter of the plots: $LTSG_PYTHON, else the one found at configure time.
std::string PythonInterpreter() {
  const char* env = std::getenv("LTSG_PYTHON");
  return env != nullptr && *env != '\0' ? env : LTSG_DEFAULT_PYTHON;
}

}  // namespace

Runner AddReportCommand(CLI::App& app) {
  struct Args {
    std::string dir;
    int max_rows = 2000;
    int max_runs = 100;
  };
  auto a = std::make_shared<Args>();
  app.add_option("dir", a->dir, "Campaign directory (--retain full) or simulate output directory")
      ->required();
  app.add_option("--max-rows", a->max_rows, "Rows kept per run for plotting")
      ->check(IntegerIn<int>(2))
      ->capture_default_str();
  app.add_option("--max-runs", a->max_runs, "Runs plotted per governor")
      ->check(IntegerIn<int>(1))
      ->capture_default_str();
  return [a]() -> int {
    std::error_code ec;
    if (!fs::exists(a->dir, ec)) throw InputError(a->dir, "", "no such directory");
    if (!fs::is_directory(a->dir, ec))
      throw InputError(a->dir, "",
                       "is not a directory: ltsg report takes a campaign or simulate output "
                       "directory (a results.h5 is read with ltsg inspect)");
    // The report is written into DIR: it belongs to this job meanwhile (a campaign still
    // running there holds it).
    const fs::path dir = io::ResolveOutput(a->dir, "DIR", io::OutputShape::kDirectory);
    const io::OutputLock lock(dir.string(), CommandLine());
    std::vector<io::ReportInput> inputs;
    std::vector<Row> rows;
    std::string scenario_toml;
    std::string kind;
    json summaries = json::object();  // per governor: what report.json carries
    // results.h5 when it holds the trajectories, else the CSVs of an older or --format csv run.
    std::shared_ptr<const io::ResultsFile> results;
    if (fs::exists(dir / "results.h5")) {
      results = std::make_shared<const io::ResultsFile>(dir / "results.h5");
      if (results->info().retain != "full") results.reset();
    }
    auto from_results = [&](const std::string& g, long k) -> std::optional<io::ReportRun> {
      const long i = results ? results->Find(g, static_cast<std::uint64_t>(k)) : -1;
      if (i < 0) return std::nullopt;
      const io::ResultsRun& run = results->runs()[static_cast<std::size_t>(i)];
      return io::ReportRun{k, sim::ToString(run.record.status), [results, i]() {
                             return results->Trajectory(static_cast<std::size_t>(i));
                           }};
    };
    // A campaign's CSV is checked against its record, as inspect and --resume check it.
    auto from_csv = [](const fs::path& p, long k, const std::string& status,
                       const std::optional<io::RunRecord>& record = std::nullopt) {
      return io::ReportRun{
          k, status, [p, record]() {
            io::TrajectoryTable t = io::ReadTrajectoryCsv(p.string());
            return record ? io::CheckedTrajectory(std::move(t), *record, p.string()) : t;
          }};
    };
    if (fs::exists(dir / "manifest.json") &&
        ReadJson(dir / "manifest.json").value("kind", "") == "campaign") {
      kind = "campaign";
      const json m = ReadJson(dir / "manifest.json");
      const json s = ReadJson(dir / "summary.json");
      scenario_toml = (dir / "config.resolved.toml").string();
      const std::vector<std::string> governors = m.at("governors").get<std::vector<std::string>>();
      for (const std::string& g : governors) {
        io::ReportInput in{g, {}};
        const int runs = m.at("runs").get<int>();
        for (int k = 0; k < runs && static_cast<int>(in.runs.size()) < a->max_runs; ++k) {
          if (std::optional<io::ReportRun> r = from_results(g, k)) {
            in.runs.push_back(std::move(*r));
            continue;
          }
          const fs::path p = dir / "runs" / g / fmt::format("run_{:06d}.trajectory.csv", k);
          if (!fs::exists(p))
            throw InputError((dir / "results.h5").string(), fmt::format("run {} ({})", k, g),
                             "no trajectory kept: run the campaign with --retain full");
          const fs::path rec = io::RecordPath(dir, g, static_cast<std::uint64_t>(k));
          const io::RunRecord record = io::ReadRunRecord(rec.string());
          in.runs.push_back(from_csv(p, k, sim::ToString(record.status), record));
        }
        inputs.push_back(in);
        const json& gj = s.at("governors").at(g);
        summaries[g] = gj;
        Row r;
        r.governor = g;
        r.runs = gj.value("runs", 0);
        r.successes = r.runs - gj.value("failures", 0);
        r.c = io::ReadSummaryCounters((dir / "summary.json").string(), g);
        r.mean_s = gj.value("update_time_mean_s", 0.0);
        r.worst_s = gj.value("update_time_max_s", 0.0);
        r.dv = gj.value("delta_v_mean_km_s", 0.0);
        r.avoided = gj.value("bisections_avoided", 0.0);
        r.inference_s = gj.value("inference_time_mean_s", 0.0);
        r.verification_s = gj.value("verification_time_mean_s", 0.0);
        r.bisection_s = gj.value("bisection_time_mean_s", 0.0);
        r.inference = InferenceOf(m);
        rows.push_back(r);
      }
    } else {
      kind = "mission";
      // A comparison (OUT/<governor>/) or a single mission (OUT/ itself), never both: files of
      // an older single-governor run in OUT/ are ignored when governor subdirectories exist.
      std::vector<fs::path> subdirs;
      for (const auto& e : fs::directory_iterator(dir))
        if (e.is_directory() && fs::exists(e.path() / "trajectory.csv") &&
            fs::exists(e.path() / "summary.json"))
          subdirs.push_back(e.path());
      std::sort(subdirs.begin(), subdirs.end());
      if (subdirs.empty() && fs::exists(dir / "trajectory.csv")) subdirs.push_back(dir);
      if (subdirs.empty())
        throw InputError(
            a->dir, "",
            "neither a campaign (manifest.json) nor a simulate output (trajectory.csv)");
      for (const fs::path& sd : subdirs) {
        const json s = ReadJson(sd / "summary.json");
        const std::string g = s.at("governor").get<std::string>();
        const long k = s.value("run_index", json()).is_number() ? s["run_index"].get<long>() : 0;
        std::optional<io::ReportRun> run = from_results(g, k);
        if (!run) run = from_csv(sd / "trajectory.csv", k, s.value("status", ""));
        inputs.push_back({g, {std::move(*run)}});
        summaries[g] = s;
        scenario_toml = (sd / "config.resolved.toml").string();
        Row r;
        r.governor = g;
        r.runs = 1;
        r.successes = s.value("success", false) ? 1 : 0;
        r.c = io::ReadSummaryCounters((sd / "summary.json").string());
        r.mean_s = s.value("update_time_mean_s", 0.0);
        r.worst_s = s.value("update_time_max_s", 0.0);
        r.dv = s.value("delta_v_km_s", 0.0);
        r.avoided = s.value("bisections_avoided", 0.0);
        if (s.contains("learned")) r.inference = InferenceOf(s["learned"]);
        const double active = static_cast<double>(r.c.active_updates);
        if (s.contains("time_breakdown_s") && active > 0) {
          r.inference_s = s["time_breakdown_s"].value("inference", 0.0) / active;
          r.verification_s = s["time_breakdown_s"].value("verification", 0.0) / active;
          r.bisection_s = s["time_breakdown_s"].value("bisection", 0.0) / active;
        }
        rows.push_back(r);
      }
    }
    const io::Scenario sc = io::ParseScenario(ReadText(scenario_toml), scenario_toml);
    const fs::path figures = dir / "figures";
    io::WriteReportData(inputs, (figures / "data").string(), a->max_rows);
    const std::string script = ReportScript();
    const std::string python = PythonInterpreter();
    std::string cmd = fmt::format(
        "MPLBACKEND=Agg '{}' '{}' '{}' '{}' '{}' {} {}", python, script,
        (figures / "data").string(), figures.string(), sc.name,
        sc.closed_loop.constraints.cone_half_angle_rad * 180.0 / 3.141592653589793,
        sc.closed_loop.constraints.approach == constraints::ApproachSide::kPlusVbar ? "+vbar"
                                                                                    : "-vbar");
    for (const auto& in : inputs) cmd += " " + in.governor;
    if (std::system(cmd.c_str()) != 0)
      throw std::runtime_error(fmt::format(
          "plotting failed: {} (needs {} with numpy and matplotlib, Debian python3-matplotlib; "
          "another interpreter: LTSG_PYTHON=/path/to/python3)",
          cmd, python));
    std::string md = fmt::format(
        "# ltsg report: {} ({})\n\nSource: `{}` ({} {}), scenario hash `{}`.\n\n", sc.name, kind,
        a->dir, kind == "campaign" ? "campaign" : "mission",
        kind == "campaign" ? fmt::format("of {} runs", rows.empty() ? 0 : rows[0].runs) : "",
        sc.hash.substr(0, 16));
    md += "## Table 3\n\n" + Table(sc.name, rows) + "\n";
    md +=
        "Times are wall-clock per active governor update on this machine (single thread per run); "
        "the paper's were measured on its own hardware with its own implementation.\n\n";
    if (kind == "campaign") md += Spread(summaries) + "\n";
    md +=
        "## Figures\n\nInteractive: [report.html](report.html) (3-D view in the VNB frame, "
        "every run, linked time histories).\n\n";
    for (const char* f :
         {"trajectories_vnb", "relative_state", "constraints", "control_and_time_shift"})
      md += fmt::format("![{}](figures/{}.png)\n\n", f, f);
    io::WriteFileAtomic((dir / "report.md").string(), md);

    // report.html: the same data and table, interactive (scripts/report_html.py, plotly).
    json meta = {
        {"scenario", sc.name},
        {"scenario_hash", sc.hash},
        {"kind", kind},
        {"source", a->dir},
        {"cone_half_angle_deg",
         sc.closed_loop.constraints.cone_half_angle_rad * 180.0 / 3.141592653589793},
        {"approach", sc.closed_loop.constraints.approach == constraints::ApproachSide::kPlusVbar
                         ? "+vbar"
                         : "-vbar"},
        {"summaries", summaries}};
    json table = json::array();
    for (const Row& r : rows)
      table.push_back({{"governor", r.governor},
                       {"runs", r.runs},
                       {"successes", r.successes},
                       {"violations", r.c.violations},
                       {"mean_update_ms", 1e3 * r.mean_s},
                       {"worst_update_ms", 1e3 * r.worst_s},
                       {"mean_delta_v_km_s", r.dv},
                       {"bisections_avoided", r.avoided}});
    meta["table"] = table;
    PaperRow pt{}, pl{};
    if (PaperRows(sc.name, &pt, &pl))
      meta["paper"] = json::array({{{"governor", "tsg"},
                                    {"mean_update_ms", 1e3 * pt.mean_s},
                                    {"worst_update_ms", 1e3 * pt.worst_s},
                                    {"mean_delta_v_km_s", pt.dv}},
                                   {{"governor", "ltsg"},
                                    {"mean_update_ms", 1e3 * pl.mean_s},
                                    {"worst_update_ms", 1e3 * pl.worst_s},
                                    {"mean_delta_v_km_s", pl.dv},
                                    {"bisections_avoided", sc.name == "leo" ? 0.954 : 0.951}}});
    json runs_meta = json::object();
    for (const auto& in : inputs) {
      json list = json::array();
      for (const auto& r : in.runs) list.push_back({{"run", r.run_index}, {"status", r.status}});
      runs_meta[in.governor] = list;
    }
    meta["runs"] = runs_meta;
    meta["table3_markdown"] = Table(sc.name, rows);
    io::WriteFileAtomic((figures / "data" / "report.json").string(), meta.dump(1) + "\n");
    const std::string html_cmd =
        fmt::format("'{}' '{}' '{}' '{}' '{}'", python, ReportScript("report_html.py"),
                    (figures / "data").string(), (dir / "report.html").string(),
                    fmt::join(GovernorNames(inputs), ","));
    if (std::system(html_cmd.c_str()) != 0)
      throw std::runtime_error(fmt::format(
          "report.html failed: {} (needs {} with plotly, Debian python3-plotly; report.md and "
          "the PNGs are written)",
          html_cmd, python));
    fmt::print("{}/report.md, {}/report.html and {}/*.png written\n", a->dir, a->dir,
               figures.string());
    return 0;
  };
}

}  // namespace ltsg::apps
