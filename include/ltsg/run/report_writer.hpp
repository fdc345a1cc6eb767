// SPDX-License-Identifier: MIT
// Writing a report into its directory (README "Report"): report.md, figures/*.png and
// report.html from run::BuildReport's data, plotted by scripts/report_figures.py and
// report_html.py. `ltsg report` and Python's ltsg.report() call this one function.
#pragma once

#include <string>
#include <vector>

namespace ltsg::run {

struct ReportOptions {
  int max_rows = 2000;      ///< buckets per run in the plot data (extremes kept, WriteReportData)
  int max_runs = 100;       ///< runs plotted per governor
  std::string python;       ///< interpreter of the scripts ("" = $LTSG_PYTHON, else the build's)
  std::string scripts_dir;  ///< "" = $LTSG_SCRIPTS_DIR, else share/ltsg/scripts, else the source
  std::string command;      ///< who writes (the output lock's record)
};

/// What was written, for the caller to print.
struct ReportFiles {
  std::string markdown, html, figures;
};

/// Locks `dir` (a campaign or simulate output), reads it (BuildReport) and writes the report
/// into it. Throws InputError for a directory that holds neither, std::runtime_error naming the
/// command when a plotting script fails (report.md and the PNGs stay when only the HTML fails).
ReportFiles WriteReport(const std::string& dir, const ReportOptions& options);

/// Runs argv (PATH searched) with `env` entries before the inherited environment; returns the
/// exit status (128 + signal when killed).
int RunSubprocess(const std::vector<std::string>& argv, const std::vector<std::string>& env = {});

}  // namespace ltsg::run
