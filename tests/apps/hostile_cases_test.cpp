// SPDX-License-Identifier: MIT
// Hostile cases a new user (or a careless script) tries, each refused with its reason or given
// the right outcome: outputs that are not ours, integers out of range, degenerate keys, fast
// contacts, and edited inputs that would change a flight (README, "Outputs" and "Exit codes").
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "testing/cli.hpp"
#include "testing/fixtures.hpp"

namespace ltsg {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using testing::CliRun;
CliRun RunCli(const std::string& args) {
  return testing::RunShell(std::string(LTSG_CLI_PATH) + " " + args);
}
std::string Read(const fs::path& p) { return testing::ReadFile(p); }

void Write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Adds `delta` to element (row, col) of the 2-D double array `name` of an HDF5 file.
void NudgeH5(const fs::path& file, const char* name, hsize_t row, hsize_t col, double delta) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  ASSERT_GE(d, 0) << name;
  const hid_t space = H5Dget_space(d);
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_ndims(space);
  H5Sget_simple_extent_dims(space, dims, nullptr);
  const hsize_t start[2] = {row, col}, count[2] = {1, 1};
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const hid_t mem = H5Screate_simple(1, count, nullptr);
  double v = 0.0;
  ASSERT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, &v), 0);
  v += delta;
  ASSERT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, &v), 0);
  (void)rank;
  H5Sclose(mem);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
}

// Replaces the string attribute `attr` of object `name` of an HDF5 file.
void SetH5String(const fs::path& file, const char* name, const char* attr, const std::string& v) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t o = H5Oopen(f, name, H5P_DEFAULT);
  ASSERT_GE(o, 0) << name;
  H5Adelete(o, attr);
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, v.size());
  const hid_t s = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(o, attr, t, s, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(H5Awrite(a, t, v.c_str()), 0);
  H5Aclose(a);
  H5Sclose(s);
  H5Tclose(t);
  H5Oclose(o);
  H5Fclose(f);
}

// Replaces the root attribute `attr` of an HDF5 file by a 64-bit integer.
void SetH5Int64(const fs::path& file, const char* attr, std::int64_t v) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Adelete(f, attr);
  const hid_t s = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, attr, H5T_STD_I64LE, s, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(H5Awrite(a, H5T_NATIVE_INT64, &v), 0);
  H5Aclose(a);
  H5Sclose(s);
  H5Fclose(f);
}

// Adds `delta` to member "delta_v_km_s" of row 0 of the runs table.
void NudgeRunsTable(const fs::path& file, double delta) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, "runs", H5P_DEFAULT);
  const hid_t t = H5Tcreate(H5T_COMPOUND, sizeof(double));
  H5Tinsert(t, "delta_v_km_s", 0, H5T_NATIVE_DOUBLE);
  const hid_t space = H5Dget_space(d);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  std::vector<double> v(n);
  ASSERT_GE(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  v[0] += delta;
  ASSERT_GE(H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  H5Sclose(space);
  H5Tclose(t);
  H5Dclose(d);
  H5Fclose(f);
}

class HostileTest : public testing::TempDirTest {
 protected:
  HostileTest() : TempDirTest("hostile") {}
  static std::string Leo() { return testing::SourcePath("scenarios/leo.toml"); }
  // A short LEO mission: 0.2 Chief periods.
  static std::string Short() { return Leo() + " --set mission.duration_periods=0.2"; }
  static void Expect(const CliRun& r, int code, std::initializer_list<const char*> words) {
    testing::ExpectExit(r, code, words);
  }
  // A 6-trajectory LEO dataset and a one-epoch training configuration.
  void MakeTrainingInputs() {
    ASSERT_EQ(RunCli("dataset " + Leo() + " --trajectories 6 --jobs 2 --seed 4 --quiet --out " +
                     P("d.h5"))
                  .exit_code,
              0);
    Write(dir_ / "t.toml",
          "[training]\nmax_epochs = 1\nverify_windows = 5\n[far]\nhidden = 4\n[near]\nhidden = "
          "4\n[initial]\nhidden = 4\n");
  }
  std::string Train(const std::string& data, const std::string& out) const {
    return "train --data " + data + " --scenario " + Leo() + " --config " + P("t.toml") +
           " --quiet --out " + out;
  }
};

TEST_F(HostileTest, TrainNeverReplacesWhatIsNotAModelWithoutForce) {
  MakeTrainingInputs();
  // Files of the user's, a finished simulate output, the dataset's own directory.
  fs::create_directories(dir_ / "user");
  Write(dir_ / "user" / "notes.txt", "mine");
  Expect(RunCli(Train(P("d.h5"), P("user"))), 2, {"no model.json", "--force"});
  EXPECT_EQ(Read(dir_ / "user" / "notes.txt"), "mine");
  ASSERT_EQ(RunCli("simulate " + Short() + " --quiet --out " + P("sim")).exit_code, 0);
  Expect(RunCli(Train(P("d.h5"), P("sim"))), 2, {"no model.json"});
  EXPECT_TRUE(fs::exists(dir_ / "sim" / "summary.json"));
  fs::create_directories(dir_ / "sb");
  fs::copy_file(dir_ / "d.h5", dir_ / "sb" / "d.h5");
  Expect(RunCli(Train(P("sb/d.h5"), P("sb")) + " --force"), 2, {"an input of this command"});
  EXPECT_TRUE(fs::exists(dir_ / "sb" / "d.h5"));
  // A FIFO (a device behaves the same): refused, left in place.
  ASSERT_EQ(::mkfifo(P("fifo").c_str(), 0644), 0);
  Expect(RunCli(Train(P("d.h5"), P("fifo"))), 2, {"a FIFO", "expected a directory"});
  EXPECT_TRUE(fs::exists(dir_ / "fifo") && !fs::is_directory(dir_ / "fifo"));
  // The same file twice, and a finished model of this same training.
  Expect(RunCli(Train(P("d.h5") + "," + P("d.h5"), P("m"))), 2, {"the same dataset as"});
  ASSERT_EQ(RunCli(Train(P("d.h5"), P("m"))).exit_code, 0);
  Expect(RunCli(Train(P("d.h5"), P("m"))), 2, {"this same training", "--resume"});
  // Degenerate folds and windows: named before any work.
  Write(dir_ / "g.toml",
        "hidden = [4]\ndropout = [0.1]\nbatch = [128]\nlearning_rate = [1e-3]\n"
        "eta = [1.0]\n");
  Expect(RunCli(Train(P("d.h5"), P("m2")) + " --grid " + P("g.toml") + " --folds 1000"), 2,
         {"--folds", "more folds than the"});
  Expect(RunCli(Train(P("d.h5"), P("m2")) + " --set learning.window_far=5000"), 2,
         {"learning.window_far", "training and"});
  EXPECT_FALSE(fs::exists(dir_ / "m2"));
  // With --force, user files are replaced as asked.
  ASSERT_EQ(RunCli(Train(P("d.h5"), P("user")) + " --force").exit_code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "user" / "model.json"));
}

TEST_F(HostileTest, OutputPathsAreResolvedOnceAndNeverSomethingElse) {
  // gains into a FIFO or a file that is not a gain table; an empty --out.
  ASSERT_EQ(::mkfifo(P("fifo").c_str(), 0644), 0);
  Expect(RunCli("gains " + Leo() + " --out " + P("fifo")), 2, {"a FIFO"});
  Write(dir_ / "mine.csv", "a,b\n1,2\n");
  Expect(RunCli("gains " + Leo() + " --out " + P("mine.csv")), 2, {"not an ltsg gain table"});
  EXPECT_EQ(Read(dir_ / "mine.csv"), "a,b\n1,2\n");
  Expect(RunCli("simulate " + Short() + " --out ''"), 2, {"an empty path"});
  Expect(RunCli("campaign " + Short() + " --runs 1 --out ''"), 2, {"an empty path"});
  // A symlinked --out: the target is written, the link stays a link.
  fs::create_directories(dir_ / "real");
  fs::create_directory_symlink(dir_ / "real", dir_ / "link");
  ASSERT_EQ(RunCli("simulate " + Short() + " --quiet --out " + P("link")).exit_code, 0);
  EXPECT_TRUE(fs::is_symlink(dir_ / "link"));
  EXPECT_TRUE(fs::exists(dir_ / "real" / "summary.json"));
  ASSERT_EQ(RunCli("simulate " + Short() + " --quiet --governor none --out " + P("link")).exit_code,
            0);
  EXPECT_TRUE(fs::is_symlink(dir_ / "link"));
  EXPECT_NE(Read(dir_ / "real" / "summary.json").find("\"governor\": \"none\""), std::string::npos);
  // A symlink loop, as output and as input.
  fs::create_symlink(dir_ / "loop", dir_ / "loop");
  Expect(RunCli("simulate " + Short() + " --out " + P("loop")), 2, {"symlink loop"});
  Expect(RunCli("simulate " + P("loop")), 2, {"symlink loop"});
  // A scenario name is one path component of the default output.
  const fs::path cwd = fs::current_path();
  fs::create_directories(dir_ / "work");
  fs::current_path(dir_ / "work");
  const CliRun r = RunCli("simulate " + Short() + " --quiet --set scenario.name=../../x");
  fs::current_path(cwd);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "work" / "out" / "_.._x-tsg" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir_ / "x-tsg"));
  // rerun --out into another campaign's directory; report on a file.
  ASSERT_EQ(RunCli("campaign " + Short() + " --runs 1 --quiet --out " + P("c")).exit_code, 0);
  ASSERT_EQ(RunCli("campaign " + Short() + " --runs 1 --seed 2 --quiet --out " + P("c2")).exit_code,
            0);
  Expect(RunCli("rerun " + P("c") + " --case 0 --out " + P("c2")), 2,
         {"not a re-flown run of ltsg rerun"});
  ASSERT_EQ(RunCli("rerun " + P("c") + " --case 0 --out " + P("re")).exit_code, 0);
  ASSERT_EQ(RunCli("rerun " + P("c") + " --case 0 --out " + P("re")).exit_code, 0);  // its own
  Expect(RunCli("report " + P("c") + "/results.h5"), 2, {"is not a directory", "ltsg inspect"});
}

TEST_F(HostileTest, IntegersAreExactAndMessagesSayWhy) {
  const std::string o = " --out " + P("o");
  Expect(RunCli("simulate " + Short() + " --seed 18446744073709551616" + o), 2,
         {"--seed", "18446744073709551616 is out of range"});
  Expect(RunCli("simulate " + Short() + " --run-index 99999999999999999999999" + o), 2,
         {"--run-index", "out of range"});
  Expect(RunCli("simulate " + Short() + " --seed ''" + o), 2, {"--seed", "empty"});
  Expect(RunCli("simulate " + Short() + " --seed 1e3" + o), 2, {"\"1e3\" is not an integer"});
  Expect(RunCli("dataset " + Short() + " --seed 18446744073709551616 --out " + P("d.h5")), 2,
         {"out of range"});
  Expect(RunCli("campaign " + Short() + " --runs 2 --shard 1/4294967297" + o), 2,
         {"--shard", "M: 4294967297 is out of range"});
  Expect(RunCli("campaign " + Short() + " --runs 2 --mpi --shard 0/2" + o), 2,
         {"--shard", "cannot be combined with --mpi"});
  Expect(RunCli("train --data " + P("d.h5") + " --scenario " + Leo() + " --train-stride 0" + o), 2,
         {"--train-stride", "0 is out of range: expected an integer in [1, "});
  Expect(RunCli("dataset " + Short() + " --relabel-with models/leo --round 0 --out " + P("d.h5")),
         2, {"--round", "[1, "});
  Expect(RunCli("simulate " + Short() + " --set controller.substeps=18446744073709551616" + o), 2,
         {"controller.substeps", "out of the range of a TOML integer"});
  Expect(
      RunCli("simulate " + Short() + " --set \"$(printf 'controller.substeps=4\\nbogus=3')\"" + o),
      2, {"line break"});
  EXPECT_FALSE(fs::exists(P("o")));
}

TEST_F(HostileTest, DegenerateKeysAreNamedBeforeAnyWork) {
  const std::string o = " --out " + P("o");
  for (const auto& [set, key] : std::vector<std::pair<std::string, const char*>>{
           {"governor.update_period_s=1e300", "governor.update_period_s"},
           {"controller.q_diag=[0.0,0.0,0.0,0.0,0.0,0.0]", "controller.q_diag"},
           {"controller.r_diag=[1e-300,1e-300,1e-300]", "controller.r_diag"},
           {"constraints.r_contact_km=100", "constraints.r_contact_km"},
           {"faults.nav_position_sigma_km=1e300", "faults.nav_position_sigma_km"},
           {"dispersion.max_draws=1000000", "dispersion.max_draws"}})
    Expect(RunCli("simulate " + Short() + " --set " + set + o), 2, {key});
  EXPECT_FALSE(fs::exists(P("o")));
}

TEST_F(HostileTest, AFastContactIsAHardContactNeverADocking) {
  // At the Chief at 42 m/s, and 4 m away closing at 15 m/s (the bound there is 1.08 m/s).
  for (const auto& [dr, dv] : std::vector<std::pair<std::string, std::string>>{
           {"[0.0,0.0,0.0]", "[0.042,0.0,0.0]"}, {"[0.004,0.0,0.0]", "[-0.015,0.0,0.0]"}}) {
    for (const char* gov : {"tsg", "none"}) {
      const std::string out = P(std::string("h") + gov);
      const CliRun r = RunCli("simulate " + Short() + " --quiet --governor " + gov +
                              " --set deputy.dr_eci_km=" + dr + " --set deputy.dv_eci_km_s=" + dv +
                              " --out " + out);
      ASSERT_EQ(r.exit_code, 0) << r.output;
      const json s = json::parse(Read(fs::path(out) / "summary.json"));
      EXPECT_EQ(s["status"], "hard_contact") << dr << dv << gov;
      EXPECT_FALSE(s["success"].get<bool>());
      EXPECT_TRUE(s["dock_time_s"].is_null()) << s["dock_time_s"];
      EXPECT_EQ(s["hard_contact_time_s"], 0.0);
    }
  }
  // A soft contact is still a docking.
  ASSERT_EQ(RunCli("simulate " + Short() +
                   " --quiet --set deputy.dr_eci_km=[0.0,0.0,0.0] --set "
                   "deputy.dv_eci_km_s=[0.0,0.0,0.0] --out " +
                   P("soft"))
                .exit_code,
            0);
  EXPECT_EQ(json::parse(Read(dir_ / "soft" / "summary.json"))["status"], "success");
}

TEST_F(HostileTest, EditedInputsThatChangeAFlightAreRefused) {
  // model.json's normalization (only its name may change).
  fs::copy(testing::SourcePath("models/leo"), dir_ / "model", fs::copy_options::recursive);
  json m = json::parse(Read(dir_ / "model" / "model.json"));
  m["name"] = "renamed";
  Write(dir_ / "model" / "model.json", m.dump(1));
  const std::string fly = "simulate " + Leo() + " --governor ltsg --quiet --models " + P("model");
  ASSERT_EQ(RunCli(fly + " --out " + P("o")).exit_code, 0);
  m["phases"][1]["normalization"]["min_s"] =
      m["phases"][1]["normalization"]["min_s"].get<double>() * 1.5;
  Write(dir_ / "model" / "model.json", m.dump(1));
  Expect(RunCli(fly + " --out " + P("o2")), 3, {"content_sha256", "edited"});

  // A campaign record edited, and a truncated CSV trajectory, kept by --resume.
  const std::string camp = "campaign " + Short() + " --runs 2 --quiet --retain full --format csv";
  ASSERT_EQ(RunCli(camp + " --out " + P("c")).exit_code, 0);
  fs::remove(dir_ / "c" / "summary.json");
  const fs::path rec = dir_ / "c" / "runs" / "tsg" / "run_000001.json";
  std::string text = Read(rec);
  text.replace(text.find("\"delta_v_km_s\": "), 16, "\"delta_v_km_s\": 1");
  Write(rec, text);
  Expect(RunCli(camp + " --resume --out " + P("c")), 2, {"run_000001.json", "record_sha256"});
  fs::remove(rec);
  const fs::path traj = dir_ / "c" / "runs" / "tsg" / "run_000000.trajectory.csv";
  const std::string csv = Read(traj);
  const std::string inspect =
      "inspect " + (dir_ / "c" / "runs" / "tsg" / "run_000000.json").string();
  Write(traj, csv.substr(0, csv.size() / 2));  // mid-row
  Expect(RunCli(inspect), 2, {"run_000000.trajectory.csv", "malformed row"});
  Write(traj, csv.substr(0, csv.rfind('\n', csv.size() / 2) + 1));  // whole rows: the hash tells
  Expect(RunCli(inspect), 4, {"run_000000.trajectory.csv", "trajectory_sha256"});
  Expect(RunCli(camp + " --resume --out " + P("c")), 4, {"run_000000.trajectory.csv"});

  // results.h5: a trajectory value, a VNB value, the runs table and a units attribute.
  const std::string base = "simulate " + Short() + " --quiet --governor tsg --out ";
  for (int edit = 0; edit < 4; ++edit) {
    const fs::path out = dir_ / ("r" + std::to_string(edit));
    ASSERT_EQ(RunCli(base + out.string()).exit_code, 0);
    const fs::path h5 = out / "results.h5";
    if (edit == 0) NudgeH5(h5, "trajectories/deputy_eci", 5, 0, 1.0);
    if (edit == 1) NudgeH5(h5, "trajectories/rel_position_vnb_km", 5, 0, 1.0);
    if (edit == 2) NudgeRunsTable(h5, 0.1);
    if (edit == 3) SetH5String(h5, "trajectories/deputy_eci", "units", "m, m/s");
    Expect(RunCli("inspect " + h5.string()), 4, {"results.h5"});
    const CliRun report = RunCli("report " + out.string());
    EXPECT_EQ(report.exit_code, 4) << edit << report.output;
  }
}

TEST_F(HostileTest, ADamagedDatasetPartIsRefusedNeverAssembled) {
  const std::string cmd = "dataset " + Short() + " --trajectories 2 --jobs 1 --quiet --keep-parts";
  ASSERT_EQ(RunCli(cmd + " --out " + P("d.h5")).exit_code, 0);
  const fs::path part = dir_ / "d.h5.parts" / "traj_000001.bin";
  std::string bytes = Read(part);
  bytes[100] = static_cast<char>(bytes[100] ^ 0x10);  // one bit of a sample
  Write(part, bytes);
  fs::remove(dir_ / "d.h5");
  Expect(RunCli(cmd + " --resume --out " + P("d.h5")), 4, {"traj_000001.bin", "sha256"});
  EXPECT_FALSE(fs::exists(dir_ / "d.h5"));
  fs::remove(part);  // as the message says: the trajectory is flown again
  ASSERT_EQ(RunCli(cmd + " --resume --out " + P("d.h5")).exit_code, 0);
  // A schema version past 2^32 is reported as written, not narrowed to 2147483647.
  SetH5Int64(dir_ / "d.h5", "schema_version", (std::int64_t{1} << 32) + 1);
  Expect(RunCli("inspect " + P("d.h5")), 4, {"schema_version", "4294967297 is not supported"});
}

TEST_F(HostileTest, RetainNoneShardsMergeAndAMissingAggregateIsNeverReportedWritten) {
  const std::string c = "campaign " + Short() + " --runs 2 --jobs 1 --quiet";
  ASSERT_EQ(RunCli(c + " --out " + P("one")).exit_code, 0);
  for (const char* s : {"0", "1"})
    ASSERT_EQ(RunCli(c + " --retain none --shard " + std::string(s) + "/2 --out " +
                     P(std::string("s") + s))
                  .exit_code,
              0);
  const CliRun merged = RunCli("merge " + P("s0") + " " + P("s1") + " --out " + P("m"));
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  EXPECT_EQ(json::parse(Read(dir_ / "m" / "summary.json"))["results_sha256"],
            json::parse(Read(dir_ / "one" / "summary.json"))["results_sha256"]);
  EXPECT_FALSE(fs::exists(dir_ / "m" / "runs"));
  // results.h5 deleted from a finished campaign: rebuilt from the records, or refused.
  fs::remove(dir_ / "one" / "results.h5");
  ASSERT_EQ(RunCli(c + " --resume --out " + P("one")).exit_code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "one" / "results.h5"));
  fs::remove(dir_ / "s0" / "results.h5");
  Expect(RunCli(c + " --retain none --shard 0/2 --resume --out " + P("s0")), 2,
         {"results.h5", "cannot be rebuilt"});
}

TEST_F(HostileTest, ATrainingResumesOnlyOnItsOwnData) {
  MakeTrainingInputs();
  ASSERT_EQ(
      RunCli("dataset " + Leo() + " --trajectories 6 --jobs 2 --seed 5 --quiet --out " + P("e.h5"))
          .exit_code,
      0);
  // A training of d.h5 interrupted (SIGINT) once its first checkpoint is written.
  Write(dir_ / "long.toml",
        "[training]\nmax_epochs = 100000\npatience = 100000\nverify_windows = 5\n[far]\nhidden "
        "= 4\n[near]\nhidden = 4\n[initial]\nhidden = 4\n");
  const std::string base = std::string(LTSG_CLI_PATH) + " train --scenario " + Leo() +
                           " --config " + P("long.toml") + " --quiet --out " + P("m") + " --data ";
  FILE* pipe = popen((base + P("d.h5") + " > " + P("train.log") + " 2>&1 & echo $!").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  long pid = 0;
  ASSERT_EQ(std::fscanf(pipe, "%ld", &pid), 1);
  pclose(pipe);
  bool checkpoint = false;
  for (int i = 0; i < 6000 && !checkpoint; ++i) {  // up to 10 min under the sanitizers
    for (const char* phase : {"initial", "far", "near"})
      checkpoint = checkpoint || fs::exists(dir_ / "m.work" / (std::string(phase) + ".ckpt"));
    if (!checkpoint) ::usleep(100000);
  }
  ::kill(static_cast<pid_t>(pid), SIGINT);
  while (::kill(static_cast<pid_t>(pid), 0) == 0) ::usleep(50000);
  ASSERT_TRUE(checkpoint) << Read(dir_ / "train.log");
  ASSERT_FALSE(fs::exists(dir_ / "m" / "model.json")) << Read(dir_ / "train.log");
  // Resumed with e.h5, a dataset of the same size: the checkpoint is refused, not reused.
  const CliRun r =
      RunCli(base.substr(std::string(LTSG_CLI_PATH).size() + 1) + P("e.h5") + " --resume");
  Expect(r, 2, {".ckpt", "fingerprint", "data="});
  EXPECT_FALSE(fs::exists(dir_ / "m" / "model.json"));
}

}  // namespace
}  // namespace ltsg
