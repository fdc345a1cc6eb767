// SPDX-License-Identifier: MIT
// ltsg report: figures (paper figures 6 to 13), report.md and report.html of a campaign (every
// --retain: without trajectories, tables and distributions only) or of a simulate output
// directory. Written by run::WriteReport, which Python's ltsg.report() calls too.
#include <fmt/core.h>

#include <memory>

#include "commands.hpp"
#include "ltsg/run/report_writer.hpp"

namespace ltsg::apps {

Runner AddReportCommand(CLI::App& app) {
  struct Args {
    std::string dir;
    run::ReportOptions options;
  };
  auto a = std::make_shared<Args>();
  app.add_option("dir", a->dir, "Campaign directory or simulate output directory")->required();
  app.add_option("--max-rows", a->options.max_rows,
                 "Buckets per run in the plot data (each keeps its constraint extremes)")
      ->check(IntegerIn<int>(2))
      ->capture_default_str();
  app.add_option("--max-runs", a->options.max_runs, "Runs plotted per governor")
      ->check(IntegerIn<int>(1))
      ->capture_default_str();
  return [a]() -> int {
    a->options.command = CommandLine();
    const run::ReportFiles f = run::WriteReport(a->dir, a->options);
    if (f.figures.empty()) {
      fmt::print("{} and {} written (no trajectory kept: tables and distributions only)\n",
                 f.markdown, f.html);
    } else {
      fmt::print("{}, {} and {}/*.png written\n", f.markdown, f.html, f.figures);
    }
    return 0;
  };
}

}  // namespace ltsg::apps
