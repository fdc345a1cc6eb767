// SPDX-License-Identifier: MIT
#include "ltsg/io/results.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::io {
namespace {

namespace fs = std::filesystem;

TEST(Results, AtomicWriteReplacesTheFileAndLeavesNoTemporary) {
  const fs::path dir =
      fs::temp_directory_path() / ("ltsg_results_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "a.txt").string();
  WriteFileAtomic(path, "first");
  WriteFileAtomic(path, "second");
  std::ifstream in(path);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(s, "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  EXPECT_THROW(WriteFileAtomic((dir / "missing" / "b.txt").string(), "x"), IoError);
  fs::remove_all(dir);
}

TEST(Results, SummaryHasEveryDocumentedKey) {
  const auto& model = testing::ShippedModel("leo");
  const auto& sc = testing::ShippedScenario("leo");
  sim::MissionOptions o = sc.mission;
  o.duration_periods = 0.05;
  governor::TsgGovernor gov(model, sc.tsg, &testing::ShippedCertificate("leo"));
  const sim::MissionResult r = sim::RunMission(model, &gov, testing::NominalDeputy("leo"), o);
  const auto j = nlohmann::json::parse(MissionSummaryJson(sc, {"tsg", 1, std::nullopt, 1}, r));
  for (const char* key : {"scenario",
                          "governor",
                          "seed",
                          "run_index",
                          "success",
                          "violations",
                          "max_h1",
                          "max_h2_km_s2",
                          "max_h3_km_s",
                          "final_distance_km",
                          "final_rel_speed_km_s",
                          "t_back_initial_s",
                          "dock_time_s",
                          "delta_v_km_s",
                          "active_updates",
                          "update_time_mean_s",
                          "update_time_max_s",
                          "predictions",
                          "bisection_updates",
                          "bisections_avoided"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["dock_time_s"].is_null());  // 0.05 periods is too short to dock
  EXPECT_TRUE(j["run_index"].is_null());
  const std::string csv = TrajectoryCsv(r);
  const auto header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 25);
  EXPECT_EQ(static_cast<long>(std::count(csv.begin(), csv.end(), '\n')), r.steps + 1);
}

}  // namespace
}  // namespace ltsg::io
