// SPDX-License-Identifier: MIT
// A full disk during each writer in turn (README, "Outputs"): exit 5 naming the file and its
// disk, never a signal, nothing finished lost, and the job completes once space is back. The
// disk is filled for one file at a time by the LD_PRELOAD shim tests/testing/enospc_shim.c.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ltsg/io/dataset.hpp"
#include "ltsg/io/results_file.hpp"
#include "testing/cli.hpp"
#include "testing/fixtures.hpp"

namespace ltsg {
namespace {

namespace fs = std::filesystem;

using testing::CliRun;

// Runs `ltsg ARGS`; with `match`, writes to files whose path holds it fail with ENOSPC after
// `after_bytes` bytes.
CliRun RunCli(const std::string& args, const std::string& match = "", long after_bytes = 0) {
  std::string env;
  if (!match.empty()) {
    const char* asan = std::getenv("ASAN_OPTIONS");
    // The shim is not instrumented: ASan must accept a library loaded before its runtime.
    env = "env LD_PRELOAD=" + std::string(LTSG_ENOSPC_SHIM) + " LTSG_ENOSPC_MATCH='" + match +
          "' LTSG_ENOSPC_AFTER_BYTES=" + std::to_string(after_bytes) +
          " ASAN_OPTIONS=" + (asan ? std::string(asan) + ":" : std::string()) +
          "verify_asan_link_order=0 ";
  }
  return testing::RunShell(env + LTSG_CLI_PATH + " " + args);
}

std::string Read(const fs::path& p) { return testing::ReadFile(p); }

class FullDiskTest : public testing::TempDirTest {
 protected:
  FullDiskTest() : TempDirTest("full_disk") {}
  // A short LEO mission (0.2 periods): a second under the sanitizers, enough for every file.
  static std::string Leo() {
    return testing::SourcePath("scenarios/leo.toml") + " --set mission.duration_periods=0.2";
  }
  // Exit 5, the file named and its disk, and no signal.
  static void ExpectDiskFull(const CliRun& r, const char* file) {
    EXPECT_EQ(r.exit_code, 5) << r.output;
    EXPECT_NE(r.output.find("I/O error"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << file << ": " << r.output;
    EXPECT_NE(r.output.find("MB free of"), std::string::npos) << r.output;
  }
};

TEST_F(FullDiskTest, SimulateKeepsTheOutputItReplacesAndRunsAgainOnceSpaceIsBack) {
  const std::string cmd = "simulate " + Leo() + " --quiet --out " + P("s");
  ASSERT_EQ(RunCli(cmd).exit_code, 0);
  const std::string before = Read(dir_ / "s" / "summary.json");
  for (const char* file : {"results.h5", "trajectory.csv", "summary.json"}) {
    ExpectDiskFull(RunCli(cmd, file), file);
    EXPECT_EQ(Read(dir_ / "s" / "summary.json"), before) << file;  // the finished output is kept
  }
  ExpectDiskFull(RunCli(cmd, "results.h5", 20000), "results.h5");  // midway through the file
  EXPECT_EQ(Read(dir_ / "s" / "summary.json"), before);
  ASSERT_EQ(RunCli(cmd).exit_code, 0);
  EXPECT_NO_THROW(io::ResultsFile(dir_ / "s" / "results.h5").Validate());
}

// A disk full at the manifest leaves nothing a rerun would refuse; at config.resolved.toml, a
// manifest that --resume continues.
TEST_F(FullDiskTest, ACampaignStoppedAtItsManifestRunsAgain) {
  const std::string cmd = "campaign " + Leo() + " --runs 2 --jobs 2 --quiet --out " + P("c");
  ExpectDiskFull(RunCli(cmd, "manifest.json"), "manifest.json");
  EXPECT_FALSE(fs::exists(dir_ / "c" / "runs"));
  ExpectDiskFull(RunCli(cmd, "config.resolved.toml"), "config.resolved.toml");
  EXPECT_TRUE(fs::exists(dir_ / "c" / "manifest.json"));
  EXPECT_FALSE(fs::exists(dir_ / "c" / "runs"));
  ASSERT_EQ(RunCli(cmd + " --resume").exit_code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "c" / "summary.json"));
}

TEST_F(FullDiskTest, ACampaignKeepsItsRecordsAndResumes) {
  const std::string cmd = "campaign " + Leo() + " --runs 2 --jobs 2 --quiet --out " + P("c");
  ExpectDiskFull(RunCli(cmd, "run_000001.json"), "run_000001.json");
  EXPECT_TRUE(fs::exists(dir_ / "c" / "runs" / "tsg" / "run_000000.json"));
  ExpectDiskFull(RunCli(cmd + " --resume", "results.h5"), "results.h5");
  EXPECT_TRUE(fs::exists(dir_ / "c" / "runs" / "tsg" / "run_000001.json"));
  EXPECT_FALSE(fs::exists(dir_ / "c" / "summary.json"));
  ASSERT_EQ(RunCli(cmd + " --resume").exit_code, 0);
  EXPECT_NO_THROW(io::ResultsFile(dir_ / "c" / "results.h5").Validate());
  // Shards, then their merge on a full disk: the shards are kept, the merge runs again.
  for (const char* s : {"0/2", "1/2"})
    ASSERT_EQ(RunCli("campaign " + Leo() + " --runs 2 --jobs 1 --quiet --shard " + s + " --out " +
                     P(std::string("m") + s[0]))
                  .exit_code,
              0);
  const std::string merge = "merge " + P("m0") + " " + P("m1") + " --out " + P("merged");
  ExpectDiskFull(RunCli(merge, "results.h5"), "results.h5");
  EXPECT_FALSE(fs::exists(dir_ / "merged"));
  ASSERT_EQ(RunCli(merge).exit_code, 0);
  EXPECT_EQ(io::ResultsFile(dir_ / "merged" / "results.h5").info().results_sha256,
            io::ResultsFile(dir_ / "c" / "results.h5").info().results_sha256);
}

TEST_F(FullDiskTest, ADatasetKeepsItsPartsAndAssemblesOnResume) {
  const std::string out = P("d.h5");
  const std::string cmd = "dataset " + Leo() + " --trajectories 3 --jobs 2 --quiet --out " + out;
  ExpectDiskFull(RunCli(cmd, "traj_000002.bin"), "traj_000002.bin");
  // The assembly, at its start and midway through the file.
  for (long after : {0L, 30000L}) {
    ExpectDiskFull(RunCli(cmd + " --resume", ".d.h5.tmp", after), "d.h5");
    EXPECT_FALSE(fs::exists(out));
    for (int k = 0; k < 3; ++k)
      EXPECT_TRUE(fs::exists(io::DatasetPartPath(out, static_cast<std::uint64_t>(k)))) << k;
  }
  ASSERT_EQ(RunCli(cmd + " --resume").exit_code, 0);
  EXPECT_EQ(io::ReadDataset(out).trajectories(), 3u);
}

TEST_F(FullDiskTest, GainsAndATrainingKeepWhatTheyWouldReplace) {
  const std::string gains = "gains " + Leo() + " --out " + P("g.csv");
  ASSERT_EQ(RunCli(gains).exit_code, 0);
  const std::string table = Read(dir_ / "g.csv");
  ExpectDiskFull(RunCli(gains, "g.csv", 4096), "g.csv");
  EXPECT_EQ(Read(dir_ / "g.csv"), table);

  const std::string data = P("d.h5");
  ASSERT_EQ(RunCli("dataset " + testing::SourcePath("scenarios/leo.toml") +
                   " --trajectories 6 --jobs 2 --seed 4 --quiet --out " + data)
                .exit_code,
            0);
  std::ofstream(P("t.toml")) << "[training]\nmax_epochs = 1\nverify_windows = 5\n[far]\nhidden = "
                                "4\n[near]\nhidden = 4\n[initial]\nhidden = 4\n";
  const std::string train = "train --data " + data + " --scenario " +
                            testing::SourcePath("scenarios/leo.toml") + " --config " + P("t.toml") +
                            " --quiet --out " + P("m");
  ASSERT_EQ(RunCli(train).exit_code, 0);
  const std::string model = Read(dir_ / "m" / "model.json");
  for (const char* file : {"far.h5", "model.json"}) {
    ExpectDiskFull(RunCli(train + " --force", file), file);
    EXPECT_EQ(Read(dir_ / "m" / "model.json"), model) << file;
  }
  ASSERT_EQ(RunCli(train + " --force").exit_code, 0);
}

}  // namespace
}  // namespace ltsg
