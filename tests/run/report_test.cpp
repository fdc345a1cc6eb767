// SPDX-License-Identifier: MIT
#include "ltsg/run/report.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ltsg/record/trajectory_table.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/sim/mission.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::run {
namespace {

namespace fs = std::filesystem;

// The worst (largest) and best value of the columns h1, h2, h3 of a report CSV (11, 12, 13).
std::array<std::pair<double, double>, 3> CsvExtremes(const fs::path& csv) {
  std::array<std::pair<double, double>, 3> ext;
  ext.fill({INFINITY, -INFINITY});
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string cell;
    for (int c = 0; std::getline(s, cell, ','); ++c) {
      if (c < 11) continue;
      const double x = std::stod(cell);
      if (std::isnan(x)) continue;
      ext[c - 11].first = std::min(ext[c - 11].first, x);
      ext[c - 11].second = std::max(ext[c - 11].second, x);
    }
  }
  return ext;
}

// The report keeps every extreme: h1 oscillates near its boundary with a period near 100 s in
// LEO, and a uniform decimation to 200 rows (one every 60 s) would plot a worst h1 far below the
// flown one. The plotted minimum and maximum of every constraint equal the flown ones, bit for
// bit.
TEST(ReportData, ThePlottedExtremesOfEveryConstraintAreTheFlownOnes) {
  const auto& model = testing::ShippedModel("leo");
  const auto& sc = testing::ShippedScenario("leo");
  const GovernorInstance tsg =
      MakeGovernor("tsg", sc, model, &testing::ShippedCertificate("leo"), nullptr);
  sim::MissionOptions options = MissionOptionsOf(sc, 1, 0);
  options.record_trajectory = true;
  const sim::MissionResult r = tsg.Fly(model, testing::NominalDeputy("leo"), options);
  const record::TrajectoryTable table = record::TableOf(r.trajectory);
  ASSERT_GT(table.rows(), 5000u);
  const fs::path dir = fs::temp_directory_path() / ("ltsg_report_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  WriteReportData({{"tsg", {{0, "success", [&] { return table; }}}}}, dir.string(), 200);
  const auto plotted = CsvExtremes(dir / "tsg.csv");
  for (int c = 0; c < 3; ++c) {
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < table.rows(); ++i) {
      const double x = table.row(i)[23 + c];
      if (std::isnan(x)) continue;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    // The CSV prints the shortest text of each double: it reads back to the same value.
    EXPECT_EQ(plotted[c].second, hi) << "h" << c + 1;
    EXPECT_EQ(plotted[c].first, lo) << "h" << c + 1;
  }
  std::size_t rows = 0;
  std::ifstream in(dir / "tsg.csv");
  for (std::string line; std::getline(in, line);) ++rows;
  // 200 buckets of 1 + 6 extremes, and the log-spaced rows down to docking (3 % closer each:
  // about 1000 from 50 km to 1e-11 km).
  EXPECT_LT(rows, 200u * 7u + 1100u);
  fs::remove_all(dir);
}

TEST(ReportData, ExtremeRowsKeepTheSpikeOfEachBucket) {
  record::TrajectoryTable t;
  t.values.assign(100 * record::kTrajectoryColumns, 0.0);
  const auto at = [&](std::size_t i, int c) -> double& {
    return t.values[i * record::kTrajectoryColumns + static_cast<std::size_t>(c)];
  };
  for (std::size_t i = 0; i < 100; ++i) at(i, 23) = -1.0;
  at(37, 23) = -1e-9;  // a peak near the boundary
  at(38, 24) = NAN;    // inactive
  at(61, 25) = 0.5;
  const std::vector<bool> keep = ExtremeRows(t, 25);
  EXPECT_TRUE(keep[37]);
  EXPECT_TRUE(keep[61]);
  EXPECT_FALSE(keep[38] && !keep[37]);
}

}  // namespace
}  // namespace ltsg::run
