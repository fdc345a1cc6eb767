// SPDX-License-Identifier: MIT
// The data of `ltsg report` (README "Report"): Table 3 of a campaign or of a simulate
// comparison beside the paper's, the campaign's spread, and the runs to plot. The app writes
// report.md and report.json from it; scripts/report_figures.py and report_html.py plot.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ltsg/config/scenario.hpp"
#include "ltsg/io/campaign_summary.hpp"
#include "ltsg/io/results_file.hpp"
#include "ltsg/sim/mission_counters.hpp"

namespace ltsg::run {

/// The plotted runs of one governor, each read when its turn comes (memory: one run).
struct ReportRun {
  long run_index = 0;
  std::string status;                             ///< the record's ("success", "not_docked", ...)
  std::function<record::TrajectoryTable()> load;  ///< read when its turn comes (memory: one run)
};

struct ReportInput {
  std::string governor;
  std::vector<ReportRun> runs;
};

/// The plot data (the quantities of paper figures 6 to 13: VNB relative position, distances
/// and speeds to the Chief and to the virtual target, |u|, t_back, h1..h3).
/// Writes `<out_dir>/<governor>.csv` with columns run,t_s,v_km,n_km,b_km,dist_chief_km,
/// speed_chief_km_s,dist_target_km,speed_target_km_s,u_km_s2,t_back_s,h1,h2_km_s2,h3_km_s.
/// Rows kept: every k-th (so that a run has about `max_rows` buckets of k rows), the rows where
/// h1, h2 and h3 reach their minimum and maximum in each bucket (ExtremeRows: the plotted worst
/// of every constraint is the flown worst), every row that brings the Deputy 3 % closer to the
/// Chief than the last kept one (log-spaced in distance down to docking), and the last.
/// The rows of each bucket of `bucket_rows` rows where h1, h2 or h3 is smallest or largest
/// (NaN, an inactive constraint, ignored).
std::vector<bool> ExtremeRows(const record::TrajectoryTable& table, std::size_t bucket_rows);

void WriteReportData(const std::vector<ReportInput>& inputs,
                     const std::string& out_dir,
                     int max_rows);

/// One row of the paper's Table 3 (paper §V.C, Table 3; SPEC §7): 100 runs, 100 successes,
/// no violation; times per update on the paper's hardware.
struct PaperTable3Row {
  const char* scenario;  ///< "leo", "molniya"
  const char* governor;  ///< "tsg", "ltsg"
  double mean_update_s;
  double worst_update_s;
  double delta_v_mean_km_s;
  std::optional<double> bisections_avoided;  ///< the L-TSG's (paper's conclusion)
};
std::span<const PaperTable3Row> PaperTable3();
/// The paper's row of `governor` on `scenario`, or null.
const PaperTable3Row* FindPaperRow(const std::string& scenario, const std::string& governor);

/// Our row of Table 3 for one governor: over a campaign's runs or one mission.
struct ReportRow {
  std::string governor;
  long runs = 0, successes = 0;
  double mean_update_s = 0, worst_update_s = 0, delta_v_mean_km_s = 0, bisections_avoided = 0;
  double inference_s = 0, verification_s = 0, bisection_s = 0;  ///< per active update
  sim::MissionCounters counters;                                ///< summed over the runs
  std::optional<double> contact_time_mean_s;                    ///< over the runs that made contact
  std::string inference;  ///< "single, avx512": how the network ran ("" when not recorded)
};

/// One run's outcome, for the distributions of a report (every run, kept trajectory or not).
struct ReportOutcome {
  std::string governor;
  double delta_v_km_s = 0;
  std::optional<double> contact_time_s;
  double update_time_max_s = 0;
  bool success = false;
};

struct ReportData {
  std::string kind;    ///< "campaign" or "mission"
  std::string source;  ///< the directory as given
  config::Scenario scenario;
  std::vector<ReportRow> rows;
  std::vector<ReportInput> inputs;      ///< the runs to plot, per governor (none: summary only)
  std::string retain;                   ///< a campaign's --retain ("full", "summary", "none")
  std::vector<ReportOutcome> outcomes;  ///< every run of a campaign, for distributions
  std::vector<record::GovernorSummary> spread;  ///< campaign: per governor
  std::vector<std::string> summaries_json;      ///< per governor: what report.json carries
};

/// Reads a campaign directory (results.h5 with --retain full, or trajectory CSVs) or a
/// simulate output directory, at most `max_runs` runs per governor. Throws InputError naming
/// the file and the reason (no trajectory kept, neither a campaign nor a simulate output).
ReportData BuildReport(const std::filesystem::path& dir, const std::string& source, int max_runs);

/// Table 3 in Markdown, our rows and, where the scenario is the paper's, the paper's; then the
/// ratios and the L-TSG's breakdown. A governor without active updates shows "-" for times.
std::string Table3Markdown(const ReportData& report);
/// True when the scenario flies one of the paper's orbits (its name and Chief elements):
/// only then does the report set the paper's Table 3 beside ours.
bool IsPaperScenario(const config::Scenario& scenario);
/// The scenario's parameters as (name, value) rows: orbit, approach, constraints, governor,
/// start, epoch, dispersion, duration.
std::vector<std::pair<std::string, std::string>> ScenarioParameters(const config::Scenario& s);
/// report.md: the tables, the parameters and the figures (or why there are none).
std::string ReportMarkdown(const ReportData& report);
/// The campaign's spread in Markdown (empty for a mission).
std::string SpreadMarkdown(const ReportData& report);
/// report.json: the metadata, tables and runs that scripts/report_html.py reads.
std::string ReportJson(const ReportData& report);
/// The approach side as the scripts take it: "+vbar" or "-vbar".
std::string ApproachName(const config::Scenario& scenario);
/// The cone half-angle, degrees.
double ConeHalfAngleDeg(const config::Scenario& scenario);

}  // namespace ltsg::run
