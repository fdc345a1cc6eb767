// SPDX-License-Identifier: MIT
// Nothing lost, nothing silently wrong: one writer per output, resume that checks what it keeps,
// provenance that binds, and hostile files and sizes refused at once (README, "Outputs").
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "ltsg/digest/sha256.hpp"
#include "ltsg/io/dataset.hpp"
#include "ltsg/io/results_file.hpp"
#include "ltsg/run/campaign.hpp"
#include "testing/cli.hpp"
#include "testing/fixtures.hpp"

extern char** environ;

namespace ltsg {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using testing::CliRun;

CliRun RunCli(const std::string& args) {
  return testing::RunShell(std::string(LTSG_CLI_PATH) + " " + args);
}

// Starts `ltsg ARGS...` in the background (output to `log`) and returns its pid.
pid_t Spawn(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv_s = {LTSG_CLI_PATH};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Read(const fs::path& p) { return testing::ReadFile(p); }

// Waits until process `pid` holds the lock of `output` (its note is in the lock file); up to
// 5 min: under the sanitizers the model and certificate builds before the lock take 20 s or more.
bool WaitForHolder(const fs::path& output, pid_t pid) {
  const fs::path lock = output.parent_path() / ("." + output.filename().string() + ".lock");
  for (int i = 0; i < 30000; ++i) {
    if (Read(lock).find("pid " + std::to_string(pid) + " ") != std::string::npos) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;  // finished before we looked
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

class IntegrityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ltsg_integrity_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Leo() const { return testing::SourcePath("scenarios/leo.toml"); }
  std::string P(const std::string& name) const { return (dir_ / name).string(); }
  // Exit `code`, and the message names every one of `words`.
  static void Expect(const CliRun& r, int code, std::initializer_list<const char*> words) {
    EXPECT_EQ(r.exit_code, code) << r.output;
    for (const char* w : words)
      EXPECT_NE(r.output.find(w), std::string::npos) << w << ": " << r.output;
  }
  fs::path dir_;
};

TEST_F(IntegrityTest, TwoCampaignsIntoOneDirectoryNeverMix) {
  const fs::path out = dir_ / "c";
  fs::create_directories(out);  // empty: the first campaign's, and a symlink's target below
  // Six runs on one thread (~3 s, ~60 s under the sanitizers) outlast the second job's start
  // (~15 ms: it is refused at the lock, before any model is built).
  const pid_t first = Spawn({"campaign", Leo(), "--runs", "6", "--jobs", "1", "--seed", "1",
                             "--quiet", "--out", out.string()},
                            P("first.log"));
  ASSERT_GT(first, 0);
  ASSERT_TRUE(WaitForHolder(out, first)) << Read(dir_ / "first.log");
  const CliRun second =
      RunCli("campaign " + Leo() + " --runs 6 --seed 2 --quiet --out " + out.string());
  Expect(second, 2, {"being written by another job", ("pid " + std::to_string(first)).c_str()});
  // Through a symlink to it: the same output, the same lock.
  fs::create_directory_symlink(out, dir_ / "link");
  const CliRun linked =
      RunCli("campaign " + Leo() + " --runs 6 --seed 2 --quiet --out " + (dir_ / "link").string());
  Expect(linked, 2, {"being written by another job", ("pid " + std::to_string(first)).c_str()});
  ASSERT_EQ(Wait(first), 0) << Read(dir_ / "first.log");
  int records = 0;
  for (const auto& e : fs::directory_iterator(out / "runs" / "tsg")) {
    EXPECT_EQ(io::ReadRunRecord(e.path().string()).seed, 1u) << e.path();
    ++records;
  }
  EXPECT_EQ(records, 6);
}

TEST_F(IntegrityTest, TwoSimulationsIntoOneDirectoryNeverMix) {
  // The first job (two LEO missions, ~1.5 s) outlasts the second's refusal at the lock, which
  // comes before any model is built (~20 ms).
  const fs::path out = dir_ / "s";
  const pid_t first =
      Spawn({"simulate", Leo(), "--governor", "tsg,none", "--quiet", "--out", out.string()},
            P("first.log"));
  ASSERT_GT(first, 0);
  ASSERT_TRUE(WaitForHolder(out, first)) << Read(dir_ / "first.log");
  const CliRun second = RunCli("simulate " + testing::SourcePath("scenarios/molniya.toml") +
                               " --seed 3 --run-index 1 --out " + out.string());
  Expect(second, 2, {"being written by another job"});
  ASSERT_EQ(Wait(first), 0) << Read(dir_ / "first.log");
  for (const char* g : {"tsg", "none"}) {
    const json s = json::parse(Read(out / g / "summary.json"));
    EXPECT_EQ(s["governor"], g);
    EXPECT_EQ(s["scenario"], "leo");        // the first job's scenario, not the second's
    EXPECT_TRUE(s["run_index"].is_null());  // the nominal start of the first job, not the second's
  }
}

TEST_F(IntegrityTest, SimulateReplacesItsOwnOutputWholeAndRefusesOtherContent) {
  const std::string out = P("cmp");
  ASSERT_EQ(RunCli("simulate " + Leo() + " --governor tsg,none --quiet --out " + out).exit_code, 0);
  ASSERT_EQ(RunCli("report " + out).exit_code, 0);
  ASSERT_TRUE(fs::exists(out + "/report.md"));
  // Flying one governor into the comparison leaves neither the old governors nor their report.
  ASSERT_EQ(RunCli("simulate " + Leo() + " --governor none --quiet --out " + out).exit_code, 0);
  EXPECT_FALSE(fs::exists(out + "/tsg"));
  EXPECT_FALSE(fs::exists(out + "/report.md"));
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
  // A directory of other content is never replaced.
  fs::create_directories(P("mine"));
  std::ofstream(P("mine/notes.txt")) << "keep me";
  Expect(RunCli("simulate " + Leo() + " --quiet --out " + P("mine")), 2, {"holds other content"});
  EXPECT_EQ(Read(P("mine/notes.txt")), "keep me");
}

TEST_F(IntegrityTest, MergeNeverOverwritesResultsUnlessForced) {
  const std::string base = "campaign " + Leo() + " --runs 4 --seed 1 --quiet ";
  ASSERT_EQ(RunCli(base + "--shard 0/2 --out " + P("s0")).exit_code, 0);
  ASSERT_EQ(RunCli(base + "--shard 1/2 --out " + P("s1")).exit_code, 0);
  ASSERT_EQ(RunCli("campaign " + Leo() + " --runs 8 --seed 5 --quiet --out " + P("done")).exit_code,
            0);
  const std::string done = Read(dir_ / "done" / "summary.json");
  Expect(RunCli("merge " + P("s0") + " " + P("s1") + " --out " + P("done")), 2,
         {"already holds a campaign", "--force"});
  EXPECT_EQ(Read(dir_ / "done" / "summary.json"), done);
  Expect(RunCli("merge " + P("s0") + " " + P("s1") + " --out " + P("s0")), 2,
         {"is one of the shards"});
  EXPECT_EQ(json::parse(Read(dir_ / "s0" / "manifest.json"))["shard"], "0/2");
  const CliRun forced =
      RunCli("merge " + P("s0") + " " + P("s1") + " --out " + P("done") + " --force");
  ASSERT_EQ(forced.exit_code, 0) << forced.output;
  const json merged = json::parse(Read(dir_ / "done" / "summary.json"));
  EXPECT_EQ(merged["runs"], 4);
  EXPECT_EQ(merged["seed"], 1);
  EXPECT_EQ(merged["governors"]["tsg"]["runs"], 4);
  int left = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "done" / "runs" / "tsg"))
    left += e.is_regular_file();
  EXPECT_EQ(left, 4);  // none of the replaced campaign's 8 records remains
}

TEST_F(IntegrityTest, RerunChecksACampaignOfCsvHashes) {
  // A campaign as an ltsg before results.h5 wrote it: no "format" in the manifest, trajectory
  // hashes of the CSV text (docs/results.md, "Trajectory hash").
  const fs::path out = P("old");
  ASSERT_EQ(RunCli("campaign " + Leo() + " --runs 2 --quiet --out " + out.string()).exit_code, 0);
  ASSERT_EQ(RunCli("rerun " + out.string() + " --case 1 --out " + P("fresh")).exit_code, 0);
  const std::string csv_hash =
      digest::Sha256Hex(Read(P("fresh") + "/run_000001_tsg.trajectory.csv"));
  const fs::path rec = out / "runs/tsg/run_000001.json";
  json r = json::parse(Read(rec));
  ASSERT_NE(r["trajectory_sha256"], csv_hash);
  r["trajectory_sha256"] = csv_hash;
  r.erase("record_sha256");  // as an ltsg before record checksums wrote it
  std::ofstream(rec) << r.dump(2);
  // With the manifest still saying "format", the CSV hash is a difference: rerun says so.
  EXPECT_EQ(RunCli("rerun " + out.string() + " --case 1").exit_code, 1);
  json m = json::parse(Read(out / "manifest.json"));
  m.erase("format");
  std::ofstream(out / "manifest.json") << m.dump(2);
  const CliRun again = RunCli("rerun " + out.string() + " --case 1");
  EXPECT_EQ(again.exit_code, 0) << again.output;
}

TEST_F(IntegrityTest, CampaignResumeKeepsItsRetainAndRefusesForeignRecords) {
  const std::string out = P("full");
  ASSERT_EQ(RunCli("campaign " + Leo() + " --runs 3 --retain full --quiet --out " + out).exit_code,
            0);
  Expect(RunCli("campaign " + Leo() + " --runs 3 --resume --retain summary --quiet --out " + out),
         2, {"--retain", "\"full\""});
  Expect(RunCli("campaign " + Leo() + " --runs 3 --resume --retain none --quiet --out " + out), 2,
         {"--retain"});
  Expect(RunCli("campaign " + Leo() + " --runs 3 --resume --format csv --quiet --out " + out), 2,
         {"--format", "\"h5\""});
  EXPECT_GT(io::ResultsFile(out + "/results.h5").runs().at(2).rows, 0);
  ASSERT_EQ(RunCli("campaign " + Leo() + " --runs 3 --resume --quiet --out " + out).exit_code, 0);
  EXPECT_EQ(json::parse(Read(fs::path(out) / "manifest.json"))["retain"], "full");
  // --format csv keeps one CSV per run instead, results.h5 then holds the records only.
  const std::string csv = P("full-csv");
  ASSERT_EQ(
      RunCli("campaign " + Leo() + " --runs 2 --retain full --format csv --quiet --out " + csv)
          .exit_code,
      0);
  EXPECT_TRUE(fs::exists(csv + "/runs/tsg/run_000001.trajectory.csv"));
  EXPECT_EQ(io::ResultsFile(csv + "/results.h5").runs().at(1).offset, -1);
  // A record of another seed dropped into an unfinished campaign is refused on resume.
  const std::string part = P("part");
  ASSERT_EQ(RunCli("campaign " + Leo() + " --runs 3 --shard 0/1 --quiet --out " + part).exit_code,
            0);
  fs::remove(fs::path(part) / "summary.json");
  fs::remove(fs::path(part) / "runs" / "tsg" / "run_000001.json");
  ASSERT_EQ(
      RunCli("campaign " + Leo() + " --runs 3 --seed 9 --quiet --out " + P("other")).exit_code, 0);
  fs::copy_file(dir_ / "other" / "runs" / "tsg" / "run_000001.json",
                fs::path(part) / "runs" / "tsg" / "run_000001.json");
  Expect(RunCli("campaign " + Leo() + " --runs 3 --resume --quiet --out " + part), 2,
         {"run_000001.json", "seed", "another campaign"});
}

TEST_F(IntegrityTest, ResumingAFinishedDatasetIsANoOpOrAnError) {
  const std::string data = P("d.h5");
  const std::string base = "dataset " + Leo() + " --quiet --set mission.duration_periods=0.2 ";
  ASSERT_EQ(RunCli(base + "--trajectories 3 --seed 4 --out " + data).exit_code, 0);
  const std::string bytes = Read(data);
  const CliRun same = RunCli(base + "--trajectories 3 --seed 4 --resume --out " + data);
  Expect(same, 0, {});
  EXPECT_EQ(Read(data), bytes);
  Expect(RunCli(base + "--trajectories 2 --seed 4 --resume --out " + data), 2, {"--trajectories"});
  Expect(RunCli(base + "--trajectories 3 --seed 5 --resume --out " + data), 2, {"--seed"});
  EXPECT_EQ(Read(data), bytes);
}

TEST_F(IntegrityTest, AFinishedModelIsKeptByItsOwnTrainingAndReplacedOnlyWhenForced) {
  const std::string data = P("d.h5");
  ASSERT_EQ(RunCli("dataset " + Leo() + " --trajectories 6 --jobs 2 --seed 4 --quiet --out " + data)
                .exit_code,
            0);
  const std::string net =
      "verify_windows = 5\n[far]\nhidden = 4\n[near]\nhidden = 4\n"
      "[initial]\nhidden = 4\n";
  const std::string one = P("one.toml"), two = P("two.toml");
  std::ofstream(one) << "[training]\nmax_epochs = 1\n" << net;
  std::ofstream(two) << "[training]\nmax_epochs = 2\n" << net;
  const std::string model = P("m");
  const std::string base =
      "train --data " + data + " --scenario " + Leo() + " --quiet --out " + model + " --config ";
  ASSERT_EQ(RunCli(base + one).exit_code, 0);
  const std::string bytes = Read(fs::path(model) / "model.json");
  EXPECT_NE(bytes.find("max_epochs=1"), std::string::npos);
  // Again without a flag: refused, naming what it is and both ways out, the model kept.
  Expect(RunCli(base + one), 2,
         {"holds the finished model of this same training", "--resume", "--force"});
  // The same training resumed: nothing to do.
  Expect(RunCli(base + one + " --resume"), 0, {});
  EXPECT_EQ(Read(fs::path(model) / "model.json"), bytes);
  // Another training, resumed or not: refused, naming both setups.
  Expect(RunCli(base + two + " --resume"), 2, {"max_epochs: 1 there, 2 here", "--force"});
  EXPECT_EQ(Read(fs::path(model) / "model.json"), bytes);
  // Asked: replaced whole.
  ASSERT_EQ(RunCli(base + two + " --force").exit_code, 0);
  EXPECT_NE(Read(fs::path(model) / "model.json").find("max_epochs=2"), std::string::npos);
  EXPECT_FALSE(fs::exists(P("m.work")));
}

TEST_F(IntegrityTest, IntegersAreCheckedNeverNarrowed) {
  Expect(RunCli("simulate " + Leo() + " --set controller.substeps=4294967297 --out " + P("o")), 2,
         {"controller.substeps", "4294967297"});
  Expect(RunCli("simulate " + Leo() + " --set governor.max_iterations=1000000000 --out " + P("o")),
         2, {"governor.max_iterations"});
  Expect(RunCli("simulate " + Leo() + " --seed -1 --out " + P("o")), 2, {"--seed"});
  Expect(RunCli("campaign " + Leo() + " --runs -3 --out " + P("o")), 2, {"--runs"});
  Expect(RunCli("campaign " + Leo() + " --runs 2 --jobs -1 --out " + P("o")), 2, {"--jobs"});
  Expect(RunCli("dataset " + Leo() + " --trajectories -2 --out " + P("o.h5")), 2,
         {"--trajectories"});
  // A training configuration and a model file: the key named, the value as written.
  std::ofstream(P("big.toml")) << "[far]\nhidden = 4294967304\n";
  Expect(RunCli("train --data " + P("none.h5") + " --scenario " + Leo() + " --config " +
                P("big.toml") + " --out " + P("m")),
         2, {"big.toml", "far.hidden", "4294967304"});
  fs::copy(testing::SourcePath("models/leo"), dir_ / "model", fs::copy_options::recursive);
  std::string text = Read(dir_ / "model" / "model.json");
  const std::size_t at = text.find("\"hidden\": 128");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 13, "\"hidden\": 1000000000000");
  std::ofstream(dir_ / "model" / "model.json") << text;
  Expect(
      RunCli("simulate " + Leo() + " --governor ltsg --models " + P("model") + " --out " + P("o")),
      3, {"model.json", "hidden", "1000000000000"});
  EXPECT_FALSE(fs::exists(P("o")));
}

TEST_F(IntegrityTest, AttributesThatChangeAFlightAreBound) {
  // A dataset whose period_s (outside its content hash) was edited.
  const std::string data = P("d.h5");
  ASSERT_EQ(RunCli("dataset " + Leo() + " --trajectories 3 --quiet --out " + data).exit_code, 0);
  io::Dataset d = io::ReadDataset(data);
  d.period_s += 60.0;
  io::WriteDataset(d, P("edited.h5"));
  Expect(RunCli("train --data " + P("edited.h5") + " --scenario " + Leo() + " --out " + P("m")), 4,
         {"edited.h5", "period_s"});
  d = io::ReadDataset(data);
  d.p_tsg_s = 5.0;
  io::WriteDataset(d, P("edited2.h5"));
  Expect(RunCli("train --data " + P("edited2.h5") + " --scenario " + Leo() + " --out " + P("m")), 4,
         {"p_tsg_s"});
  // A model.json whose period was edited, and a far network copied over the near one.
  fs::copy(testing::SourcePath("models/leo"), dir_ / "a", fs::copy_options::recursive);
  std::string text = Read(dir_ / "a" / "model.json");
  const std::string period = "\"period_s\": 5578.400731418099";
  ASSERT_NE(text.find(period), std::string::npos);
  text.replace(text.find(period), period.size(), "\"period_s\": 5600.0");
  std::ofstream(dir_ / "a" / "model.json") << text;
  Expect(RunCli("simulate " + Leo() + " --governor ltsg --models " + P("a") + " --out " + P("o")),
         3, {"period_s"});
  fs::copy(testing::SourcePath("models/leo"), dir_ / "b", fs::copy_options::recursive);
  fs::copy_file(dir_ / "b" / "far.h5", dir_ / "b" / "near.h5",
                fs::copy_options::overwrite_existing);
  json m = json::parse(Read(dir_ / "b" / "model.json"));
  for (auto& p : m["phases"])
    if (p["phase"] == "near") p["weights_sha256"] = digest::Sha256Hex(Read(dir_ / "b" / "near.h5"));
  std::ofstream(dir_ / "b" / "model.json") << m.dump(2);
  Expect(RunCli("simulate " + Leo() + " --governor ltsg --models " + P("b") + " --out " + P("o")),
         3, {"near.h5", "attribute phase", "far"});
  // An orbit whose perigee is inside the Earth.
  Expect(RunCli("simulate " + Leo() + " --set chief.a_km=5378 --out " + P("o")), 2,
         {"chief.a_km", "perigee"});
}

TEST_F(IntegrityTest, HostileFilesAndSizesAreRefusedAtOnce) {
  const std::string fifo = P("fifo.toml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const auto t0 = std::chrono::steady_clock::now();
  Expect(RunCli("simulate " + fifo + " --out " + P("o")), 2, {"fifo.toml", "not a regular file"});
  Expect(RunCli("simulate /dev/zero --out " + P("o")), 2, {"/dev/zero", "not a regular file"});
  Expect(RunCli("train --data " + P("d.h5") + " --scenario " + Leo() + " --config " + fifo +
                " --out " + P("m")),
         2, {"not a regular file"});
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30));  // no hang
  for (const char* set :
       {"governor.tolerance_s=1e-300", "controller.substeps=100000000",
        "mission.duration_periods=1e9", "controller.dt_s=1e-6", "controller.table_step_s=1e-6"}) {
    const std::string key = std::string(set).substr(0, std::string(set).find('='));
    Expect(RunCli("simulate " + Leo() + " --set " + set + " --out " + P("o")), 2, {key.c_str()});
  }
  EXPECT_FALSE(fs::exists(P("o")));
}

}  // namespace
}  // namespace ltsg
