// SPDX-License-Identifier: MIT
// ltsg report: figures (paper figures 6 to 13) and report.md (Table 3 beside the paper's) of a
// campaign flown with --retain full, or of a `simulate --governor ltsg,tsg` output directory.
// The data is run::BuildReport's; scripts/report_figures.py and report_html.py plot it.
#include "ltsg/run/report.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/run/output_lock.hpp"
#include "ltsg/run/output_path.hpp"

namespace ltsg::apps {
namespace {

namespace fs = std::filesystem;

// A script of the report: $LTSG_SCRIPTS_DIR, else share/ltsg/scripts of the installed tree
// beside this program (bin/../share), else the source tree this program was built from.
std::string ReportScript(const char* name) {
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

// The interpreter of the plots: $LTSG_PYTHON, else the one found at configure time.
std::string PythonInterpreter() {
  const char* env = std::getenv("LTSG_PYTHON");
  return env != nullptr && *env != '\0' ? env : LTSG_DEFAULT_PYTHON;
}

std::string ReportMarkdown(const run::ReportData& r) {
  const bool campaign = r.kind == "campaign";
  std::string md =
      fmt::format("# ltsg report: {} ({})\n\nSource: `{}` ({} {}), scenario hash `{}`.\n\n",
                  r.scenario.name, r.kind, r.source, campaign ? "campaign" : "mission",
                  campaign ? fmt::format("of {} runs", r.rows.empty() ? 0 : r.rows[0].runs) : "",
                  r.scenario.hash.substr(0, 16));
  md += "## Table 3\n\n" + run::Table3Markdown(r) + "\n";
  md +=
      "Times are wall-clock per active governor update on this machine (single thread per run); "
      "the paper's were measured on its own hardware with its own implementation.\n\n";
  if (campaign) md += run::SpreadMarkdown(r) + "\n";
  md +=
      "## Figures\n\nInteractive: [report.html](report.html) (3-D view in the VNB frame, "
      "every run, linked time histories).\n\n";
  for (const char* f :
       {"trajectories_vnb", "relative_state", "constraints", "control_and_time_shift"})
    md += fmt::format("![{}](figures/{}.png)\n\n", f, f);
  return md;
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
    const fs::path dir = run::ResolveOutput(a->dir, "DIR", run::OutputShape::kDirectory);
    const run::OutputLock lock(dir.string(), CommandLine());
    const run::ReportData report = run::BuildReport(dir, a->dir, a->max_runs);
    const fs::path figures = dir / "figures";
    const fs::path data = figures / "data";
    run::WriteReportData(report.inputs, data.string(), a->max_rows);
    std::vector<std::string> governors;
    for (const auto& in : report.inputs) governors.push_back(in.governor);
    const std::string python = PythonInterpreter();
    std::vector<std::string> figures_cmd = {
        python,
        ReportScript("report_figures.py"),
        data.string(),
        figures.string(),
        report.scenario.name,
        fmt::format("{}", run::ConeHalfAngleDeg(report.scenario)),
        run::ApproachName(report.scenario)};
    figures_cmd.insert(figures_cmd.end(), governors.begin(), governors.end());
    if (RunSubprocess(figures_cmd, {"MPLBACKEND=Agg"}) != 0)
      throw std::runtime_error(fmt::format(
          "plotting failed: {} (needs {} with numpy and matplotlib, Debian python3-matplotlib; "
          "another interpreter: LTSG_PYTHON=/path/to/python3)",
          fmt::join(figures_cmd, " "), python));
    io::WriteFileAtomic((dir / "report.md").string(), ReportMarkdown(report));
    // report.html: the same data and table, interactive (scripts/report_html.py, plotly).
    io::WriteFileAtomic((data / "report.json").string(), run::ReportJson(report));
    const std::vector<std::string> html_cmd = {python, ReportScript("report_html.py"),
                                               data.string(), (dir / "report.html").string(),
                                               fmt::format("{}", fmt::join(governors, ","))};
    if (RunSubprocess(html_cmd) != 0)
      throw std::runtime_error(fmt::format(
          "report.html failed: {} (needs {} with plotly, Debian python3-plotly; report.md and "
          "the PNGs are written)",
          fmt::join(html_cmd, " "), python));
    fmt::print("{}/report.md, {}/report.html and {}/*.png written\n", a->dir, a->dir,
               figures.string());
    return 0;
  };
}

}  // namespace ltsg::apps
