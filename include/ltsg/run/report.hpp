// SPDX-License-Identifier: MIT
// The data of `ltsg report` (README "Report"): Table 3 of a campaign or of a simulate
// comparison beside the paper's, the campaign's spread, and the runs to plot. The app writes
// report.md and report.json from it; scripts/report_figures.py and report_html.py plot.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ltsg/io/campaign_summary.hpp"
#include "ltsg/io/report_data.hpp"
#include "ltsg/io/scenario_config.hpp"
#include "ltsg/sim/mission_counters.hpp"

namespace ltsg::run {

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
  std::string inference;  ///< "single, avx512": how the network ran ("" when not recorded)
};

struct ReportData {
  std::string kind;    ///< "campaign" or "mission"
  std::string source;  ///< the directory as given
  io::Scenario scenario;
  std::vector<ReportRow> rows;
  std::vector<io::ReportInput> inputs;      ///< the runs to plot, per governor
  std::vector<io::GovernorSummary> spread;  ///< campaign: per governor
  std::vector<std::string> summaries_json;  ///< per governor: what report.json carries
};

/// Reads a campaign directory (results.h5 with --retain full, or trajectory CSVs) or a
/// simulate output directory, at most `max_runs` runs per governor. Throws InputError naming
/// the file and the reason (no trajectory kept, neither a campaign nor a simulate output).
ReportData BuildReport(const std::filesystem::path& dir, const std::string& source, int max_runs);

/// Table 3 in Markdown, our rows and the paper's, then the ratios and the L-TSG's breakdown.
std::string Table3Markdown(const ReportData& report);
/// The campaign's spread in Markdown (empty for a mission).
std::string SpreadMarkdown(const ReportData& report);
/// report.json: the metadata, tables and runs that scripts/report_html.py reads.
std::string ReportJson(const ReportData& report);
/// The approach side as the scripts take it: "+vbar" or "-vbar".
std::string ApproachName(const io::Scenario& scenario);
/// The cone half-angle, degrees.
double ConeHalfAngleDeg(const io::Scenario& scenario);

}  // namespace ltsg::run
