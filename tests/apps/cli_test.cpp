// SPDX-License-Identifier: MIT
// End-to-end tests of the ltsg program: outputs, exit codes and error messages.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "testing/fixtures.hpp"

namespace ltsg {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code;
  std::string output;  // stdout and stderr
};

// Runs a shell command line, capturing stdout and stderr.
CliRun RunCommand(const std::string& cmd) {
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe != nullptr && fgets(buf.data(), buf.size(), pipe) != nullptr) out += buf.data();
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

CliRun RunCli(const std::string& args) {
  return RunCommand(std::string(LTSG_CLI_PATH) + " " + args);
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ltsg_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Leo() const { return testing::SourcePath("scenarios/leo.toml"); }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  std::string LeoText() const {
    std::ifstream in(Leo());
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  // Bad input: exit 2, message names the file and the field, no output directory.
  void ExpectInputError(const std::string& args,
                        const std::string& file,
                        const std::string& field) {
    const std::string out = (dir_ / "out").string();
    const CliRun r = RunCli(args + " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(field), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << "partial output left for: " << args;
  }
  fs::path dir_;
};

TEST_F(CliTest, SimulateWritesTheSummaryTrajectoryConfigAndManifest) {
  const std::string out = (dir_ / "leo").string();
  const CliRun r = RunCli("simulate " + Leo() + " --governor tsg --out " + out +
                          " --set governor.initial_search_step_s=0.2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("success"), std::string::npos);
  for (const char* f : {"summary.json", "trajectory.csv", "config.resolved.toml", "manifest.json"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  std::ifstream in(out + "/summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["scenario"], "leo");
  EXPECT_EQ(j["governor"], "tsg");
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_EQ(j["violations"], 0);
  EXPECT_TRUE(j["run_index"].is_null());
  std::ifstream cfg(out + "/config.resolved.toml");
  const std::string resolved((std::istreambuf_iterator<char>(cfg)),
                             std::istreambuf_iterator<char>());
  EXPECT_NE(resolved.find("initial_search_step_s = 0.2"), std::string::npos);  // --set recorded
  std::ifstream man(out + "/manifest.json");
  const auto m = nlohmann::json::parse(man);
  EXPECT_EQ(m["scenario_hash"], j["scenario_hash"]);
  EXPECT_TRUE(m.contains("git_commit"));
}

// The peer beside the governor: the comparison, the report's table and its keys.
TEST_F(CliTest, TheMpcFliesBesideTheTsgAndTheReportShowsBoth) {
  const std::string out = (dir_ / "peers").string();
  const CliRun r = RunCli("simulate " + Leo() + " --governor tsg,mpc --out " + out +
                          " --set mission.duration_periods=0.6");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* line : {"contact time (s)", "LP solves (iterations)", "plans            "})
    EXPECT_NE(r.output.find(line), std::string::npos) << line << "\n" << r.output;
  std::ifstream in(out + "/mpc/summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["success"].get<bool>()) << j["message"];
  EXPECT_TRUE(j["dock_time_s"].is_null());
  EXPECT_GT(j["contact_time_s"].get<double>(), 0.0);
  EXPECT_GT(j["lp_solves"].get<long>(), 0);
  const CliRun rep = RunCli("report " + out);
  ASSERT_EQ(rep.exit_code, 0) << rep.output;
  std::ifstream md(out + "/report.md");
  const std::string report((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  for (const char* cell :
       {"| mpc (ours) | 1 | 1 | 0 |", "| tsg (ours) | 1 | 1 | 0 |", "mean contact"})
    EXPECT_NE(report.find(cell), std::string::npos) << cell << "\n" << report;
  const CliRun keys = RunCli("keys");
  EXPECT_NE(keys.output.find("mpc.sample_s"), std::string::npos);
  // A plant the MPC does not fly: refused, naming [faults].
  ExpectInputError("simulate " + Leo() + " --governor mpc --set faults.thrust_scale=0.9", "faults",
                   "nominal plant");
}

TEST_F(CliTest, DispersedRunIsReproducible) {
  const std::string a = (dir_ / "a").string(), b = (dir_ / "b").string();
  const std::string args =
      "simulate " + Leo() +
      " --seed 5 --run-index 3 --quiet --set mission.duration_periods=0.1 --out ";
  ASSERT_EQ(RunCli(args + a).exit_code, 0);
  ASSERT_EQ(RunCli(args + b).exit_code, 0);
  std::ifstream ia(a + "/trajectory.csv"), ib(b + "/trajectory.csv");
  const std::string ta((std::istreambuf_iterator<char>(ia)), std::istreambuf_iterator<char>());
  const std::string tb((std::istreambuf_iterator<char>(ib)), std::istreambuf_iterator<char>());
  EXPECT_EQ(ta, tb);
  std::ifstream sa(a + "/summary.json");
  const auto j = nlohmann::json::parse(sa);
  EXPECT_EQ(j["run_index"], 3);
  EXPECT_EQ(j["seed"], 5);
}

TEST_F(CliTest, GainsWritesOneRowPerNode) {
  const std::string out = (dir_ / "gains.csv").string();
  ASSERT_EQ(RunCli("gains " + Leo() + " --out " + out).exit_code, 0);
  std::ifstream in(out);
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("phase_s,K00", 0), 0u);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 18);
  long rows = 0;
  while (std::getline(in, row)) ++rows;
  EXPECT_EQ(rows, testing::ShippedModel("leo").gains().size());
}

TEST_F(CliTest, MissingFileIsAnInputError) {
  ExpectInputError("simulate " + (dir_ / "nope.toml").string(), "nope.toml", "no such file");
}

TEST_F(CliTest, SyntaxErrorIsAnInputError) {
  ExpectInputError("simulate " + Write("bad.toml", LeoText() + "\n[oops\n"), "bad.toml", "line");
}

TEST_F(CliTest, UnknownKeyIsAnInputError) {
  ExpectInputError("simulate " + Write("u.toml", LeoText() + "\n[mission]\nduraton = 1\n"),
                   "u.toml", "mission");
  ExpectInputError("simulate " + Leo() + " --set governor.tolerence_s=1", "leo.toml",
                   "governor.tolerance_s");
}

TEST_F(CliTest, BadValuesAreInputErrors) {
  ExpectInputError("simulate " + Leo() + " --set controller.dt_s=0", "leo.toml", "controller.dt_s");
  ExpectInputError("simulate " + Leo() + " --set controller.dt_s=nan", "leo.toml",
                   "controller.dt_s");
  ExpectInputError("simulate " + Leo() + " --set constraints.cone_half_angle_deg=95", "leo.toml",
                   "constraints.cone_half_angle_deg");
  ExpectInputError("simulate " + Leo() + " --set chief.e=true", "leo.toml", "chief.e");
}

TEST_F(CliTest, InfeasibleInitialStateIsAnInputError) {
  ExpectInputError(
      "simulate " + Leo() +
          " --set 'deputy.dv_eci_km_s=[1.0, 1.0, 1.0]' --set governor.initial_search_step_s=2",
      "leo.toml", "deputy.dr_eci_km");
  ExpectInputError("simulate " + Leo() + " --set 'deputy.dr_eci_km=[25.9809, -27.8498, -22.7715]'",
                   "leo.toml", "violates h1");
}

// A user's own orbit and a start in VNB, from a TOML file: flies, and with an epoch writes the
// CCSDS OEM of the Chief, the Deputy and the virtual target (docs/results.md).
TEST_F(CliTest, AVnbStartOnAnOrbitOfMyOwnFliesAndWritesItsEphemeris) {
  std::ifstream leo(Leo());
  std::string text((std::istreambuf_iterator<char>(leo)), std::istreambuf_iterator<char>());
  const auto replace = [&](const std::string& line, const std::string& with) {
    const std::size_t at = text.find(line);
    ASSERT_NE(at, std::string::npos) << line;
    text.replace(at, text.find('\n', at) - at, with);
  };
  replace("a_km = ", "a_km = 7078.0");
  replace("e = 0.000551", "e = 0.012");
  replace("i_rad = ", "i_rad = 1.7209");
  replace("name = \"leo\"", "name = \"mine\"\nepoch = \"2027-03-01T12:00:00 UTC\"");
  replace("dr_eci_km = ", "dr_vnb_km = [-20.0, 0.0, -1.0]");
  replace("dv_eci_km_s = ", "dv_vnb_km_s = [0.0, 0.0, 0.0]");
  const std::string file = (dir_ / "mine.toml").string();
  std::ofstream(file) << text;
  const std::string out = (dir_ / "mine").string();
  const CliRun r = RunCli("simulate " + file + " --governor tsg --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream s(out + "/summary.json");
  const auto j = nlohmann::json::parse(s);
  EXPECT_EQ(j["status"], "success");
  EXPECT_EQ(j["epoch"], "2027-03-01T12:00:00 UTC");
  std::ifstream oem(out + "/ephemeris.oem");
  const std::string e((std::istreambuf_iterator<char>(oem)), std::istreambuf_iterator<char>());
  for (const char* line :
       {"CCSDS_OEM_VERS = 2.0", "OBJECT_NAME = DEPUTY", "TIME_SYSTEM = UTC",
        "START_TIME = 2027-03-01T12:00:00.000000", "OBJECT_NAME = VIRTUAL TARGET"})
    EXPECT_NE(e.find(line), std::string::npos) << line;
  std::ifstream cfg(out + "/config.resolved.toml");
  const std::string c((std::istreambuf_iterator<char>(cfg)), std::istreambuf_iterator<char>());
  EXPECT_NE(c.find("# given, made dr_eci_km and dv_eci_km_s: dr_vnb_km = [-20.0, 0.0, -1.0]"),
            std::string::npos)
      << c;
  // Ahead instead of behind: outside the -V-bar cone, and the error says where the start is.
  ExpectInputError("simulate " + file + " --set 'deputy.dr_vnb_km=[20.0, 0.0, -1.0]'", "mine.toml",
                   "the docking axis is -vbar (-v_c), the cone's half-angle 20 deg; the Deputy is "
                   "177.1 deg off the axis");
}

TEST_F(CliTest, ThePlusVbarApproachDocksWithAPositiveShift) {
  const std::string out = (dir_ / "pv").string();
  const CliRun r = RunCli("simulate " + testing::SourcePath("scenarios/leo_plus_vbar.toml") +
                          " --governor tsg --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream s(out + "/summary.json");
  const auto j = nlohmann::json::parse(s);
  EXPECT_EQ(j["status"], "success") << r.output;
  EXPECT_EQ(j["violations"], 0);
  EXPECT_EQ(j["assurance"], "verified");
  EXPECT_GT(j["t_back_initial_s"].get<double>(), 0.0);
  EXPECT_LT(j["t_back_initial_s"].get<double>(), 10.0);  // ~30 km ahead: a few seconds, no wrap
  // The same start under the -V-bar constraints is outside their cone at t = 0.
  ExpectInputError("simulate " + testing::SourcePath("scenarios/leo_plus_vbar.toml") +
                       " --set constraints.approach=-vbar",
                   "leo_plus_vbar.toml", "violates h1");
}

TEST_F(CliTest, AStartAtTheChiefIsDockedAtTimeZero) {
  const std::string out = (dir_ / "at").string();
  CliRun r =
      RunCli("simulate " + Leo() +
             " --set 'deputy.dr_eci_km=[0.0, 0.0, 0.0]' --set 'deputy.dv_eci_km_s=[0.0, 0.0, 0.0]'"
             " --out " +
             out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream s(out + "/summary.json");
  const auto j = nlohmann::json::parse(s);
  EXPECT_EQ(j["status"], "success") << r.output;
  EXPECT_EQ(j["dock_time_s"], 0.0);
  EXPECT_EQ(j["initial_shift"]["docked"], true);
  EXPECT_EQ(j["assurance"], "verified");
  // At 9 m/s (below constraints.contact_speed_km_s) the Deputy is docked at t = 0 but its zero
  // shift does not verify (it coasts out of the contact radius): said in the printout and the
  // summary, never hidden.
  r = RunCli("simulate " + Leo() +
             " --set 'deputy.dr_eci_km=[0.0, 0.0, 0.0]' --set 'deputy.dv_eci_km_s=[-0.009, 0.0, "
             "0.0]' --out " +
             out + "2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("FLAGGED"), std::string::npos) << r.output;
  std::ifstream s2(out + "2/summary.json");
  const auto j2 = nlohmann::json::parse(s2);
  EXPECT_EQ(j2["initial_shift"]["docked"], true);
  EXPECT_EQ(j2["assurance"], "flagged");
  EXPECT_GE(j2["unverified_updates"].get<int>(), 1);
  // With the LEO start's 43 m/s it is a hard contact: a failure, never "docked at t = 0".
  r = RunCli("simulate " + Leo() + " --set 'deputy.dr_eci_km=[0.0, 0.0, 0.0]' --out " + out + "3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream s3(out + "3/summary.json");
  const auto j3 = nlohmann::json::parse(s3);
  EXPECT_EQ(j3["status"], "hard_contact");
  EXPECT_TRUE(j3["dock_time_s"].is_null());
}

TEST_F(CliTest, ARetiredKeyIsRefusedWithItsReason) {
  ExpectInputError("simulate " + Leo() + " --set faults.recover_held_shift=false", "leo.toml",
                   "no longer a key");
}

TEST_F(CliTest, BadDatasetsExitWithTheDatasetCode) {
  const std::string junk = Write("junk.h5", std::string(2048, 'j'));
  const CliRun r = RunCli("inspect " + junk);
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("junk.h5: not an HDF5 file"), std::string::npos) << r.output;
  const CliRun m = RunCli("inspect " + (dir_ / "missing.h5").string());
  EXPECT_EQ(m.exit_code, 4) << m.output;
  const std::string rec = Write("run.json", "{\"schema_version\": 1, \"run_index\": 0}");
  const CliRun j = RunCli("inspect " + rec);
  EXPECT_EQ(j.exit_code, 2) << j.output;
  EXPECT_NE(j.output.find("run.json: seed: missing field"), std::string::npos) << j.output;
}

TEST_F(CliTest, UnwritableOutputIsAnIoError) {
  const std::string file = Write("plain_file", "x");
  const CliRun r = RunCli("simulate " + Leo() + " --quiet --out " + file + "/sub");
  EXPECT_EQ(r.exit_code, 5) << r.output;
  EXPECT_NE(r.output.find("I/O error"), std::string::npos) << r.output;
  const CliRun g = RunCli("gains " + Leo() + " --out /proc/ltsg_cannot_write.csv");
  EXPECT_EQ(g.exit_code, 5) << g.output;
}

TEST_F(CliTest, BadFlagsAreInputErrors) {
  const CliRun r = RunCli("simulate " + Leo() + " --governor magic");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(RunCli("frobnicate").exit_code, 2);
  EXPECT_EQ(RunCli("--help").exit_code, 0);
}

TEST_F(CliTest, HelpGivesTheExitCodesAndTrainRunsLtsgTrain) {
  const CliRun help = RunCli("--help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* w : {"Exit codes:", "2 bad input", "6 a mission failed", "man ltsg", "train"})
    EXPECT_NE(help.output.find(w), std::string::npos) << w << ": " << help.output;
  const CliRun train = RunCli("train --help");
  EXPECT_EQ(train.exit_code, 0) << train.output;
  EXPECT_NE(train.output.find("--data"), std::string::npos) << train.output;
  EXPECT_NE(RunCli("train --version").output.find("ltsg-train 0.1"), std::string::npos);
  EXPECT_EQ(RunCli("train --data x.h5").exit_code, 2);  // ltsg-train's own parse error
  // Without ltsg-train beside it, ltsg says what is missing instead of failing obscurely.
  const fs::path alone = dir_ / "ltsg";
  fs::copy_file(LTSG_CLI_PATH, alone);
  const CliRun missing = RunCommand(alone.string() + " train --help");
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_NE(missing.output.find("ltsg-train"), std::string::npos) << missing.output;
  EXPECT_EQ(RunCommand(alone.string() + " --version").exit_code, 0);
}

TEST_F(CliTest, AFailedMissionExitsSixOnlyWhenAsked) {
  // A tenth of a period: the Deputy is still ~50 km out, so the mission does not dock.
  const std::string short_leo = "simulate " + Leo() + " --set mission.duration_periods=0.1 --quiet";
  const CliRun plain = RunCli(short_leo + " --out " + (dir_ / "a").string());
  EXPECT_EQ(plain.exit_code, 0) << plain.output;
  const CliRun asked =
      RunCli(short_leo + " --fail-on-mission-failure --out " + (dir_ / "b").string());
  EXPECT_EQ(asked.exit_code, 6) << asked.output;
  EXPECT_TRUE(fs::exists(dir_ / "b" / "summary.json"));  // written before the exit code
  const CliRun docked = RunCli("simulate " + Leo() +
                               " --set 'deputy.dr_eci_km=[0.0, 0.0, 0.0]' --set "
                               "'deputy.dv_eci_km_s=[0.0, 0.0, 0.0]' --quiet "
                               "--fail-on-mission-failure --out " +
                               (dir_ / "c").string());
  EXPECT_EQ(docked.exit_code, 0) << docked.output;
}

}  // namespace
}  // namespace ltsg

namespace ltsg {
namespace {

std::string SummaryHash(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return "missing";
  return nlohmann::json::parse(in)["results_sha256"].get<std::string>();
}

class CampaignCliTest : public CliTest {
 protected:
  std::string Args(const std::string& out) const {
    return "campaign " + Leo() + " --runs 8 --jobs 1 --seed 3 --quiet --governor tsg " +
           "--set mission.duration_periods=0.5 --out " + (dir_ / out).string();
  }
  // Starts the campaign, sends `signal` after `delay_s`, returns the exit status seen by wait.
  int Interrupt(const std::string& out, const char* signal, double delay_s) const {
    // The signal goes out only once the campaign has written its manifest, so after the handler
    // is installed: a background job of sh starts with SIGINT ignored, and the program takes
    // ~0.6 s to start (LibTorch's static initialization).
    const std::string manifest = (dir_ / out / "manifest.json").string();
    const CliRun r =
        RunCliShell(std::string(LTSG_CLI_PATH) + " " + Args(out) + " & pid=$!; " + "while [ ! -f " +
                    manifest + " ]; do sleep 0.02; done; sleep " + std::to_string(delay_s) +
                    "; kill -" + signal + " $pid; wait $pid; echo rc=$?");
    const auto pos = r.output.rfind("rc=");
    return pos == std::string::npos ? -1 : std::stoi(r.output.substr(pos + 3));
  }
  static CliRun RunCliShell(const std::string& script) {
    return RunCommand("sh -c '" + script + "'");
  }
};

TEST_F(CampaignCliTest, SigintThenResumeGivesTheUninterruptedResults) {
  ASSERT_EQ(RunCli(Args("ref")).exit_code, 0);
  const int rc = Interrupt("cut", "INT", 0.3);
  EXPECT_EQ(rc, 130);  // stopped by SIGINT part-way (8 runs take ~2 s)
  EXPECT_EQ(RunCli(Args("cut") + " --resume").exit_code, 0);
  EXPECT_EQ(SummaryHash(dir_ / "cut"), SummaryHash(dir_ / "ref"));
}

TEST_F(CampaignCliTest, KillNineThenResumeGivesTheUninterruptedResults) {
  ASSERT_EQ(RunCli(Args("ref")).exit_code, 0);
  const int rc = Interrupt("cut", "KILL", 0.3);
  EXPECT_EQ(rc, 137);  // 128 + SIGKILL
  EXPECT_EQ(RunCli(Args("cut") + " --resume").exit_code, 0);
  EXPECT_EQ(SummaryHash(dir_ / "cut"), SummaryHash(dir_ / "ref"));
}

TEST_F(CampaignCliTest, RerunReproducesACase) {
  ASSERT_EQ(RunCli(Args("ref")).exit_code, 0);
  const CliRun r = RunCli("rerun " + (dir_ / "ref").string() + " --case 5");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("reproduced bit for bit"), std::string::npos) << r.output;
  EXPECT_EQ(RunCli("rerun " + (dir_ / "ref").string() + " --case 99").exit_code, 2);
}

// A campaign kept with the default --retain summary gets its report: the tables, the scenario's
// parameters and every run's distribution, no trajectory figure; with an epoch, rerun --out
// writes the re-flown run's OEM.
TEST_F(CampaignCliTest, ASummaryOnlyCampaignGetsAReportAndRerunWritesItsEphemeris) {
  ASSERT_EQ(RunCli(Args("sum") + " --set 'scenario.epoch=2027-03-01T12:00:00 UTC'").exit_code, 0);
  const CliRun rep = RunCli("report " + (dir_ / "sum").string());
  ASSERT_EQ(rep.exit_code, 0) << rep.output;
  EXPECT_NE(rep.output.find("no trajectory kept"), std::string::npos) << rep.output;
  std::ifstream md(dir_ / "sum" / "report.md");
  const std::string report((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  for (const char* text :
       {"| tsg (ours) | 8 |", "## Scenario", "| epoch | 2027-03-01T12:00:00 UTC |",
        "kept no trajectory (--retain summary)"})
    EXPECT_NE(report.find(text), std::string::npos) << text << "\n" << report;
  EXPECT_GT(fs::file_size(dir_ / "sum" / "report.html"), 1000000u);
  EXPECT_FALSE(fs::exists(dir_ / "sum" / "figures" / "constraints.png"));
  const CliRun re =
      RunCli("rerun " + (dir_ / "sum").string() + " --case 2 --out " + (dir_ / "re").string());
  ASSERT_EQ(re.exit_code, 0) << re.output;
  std::ifstream oem(dir_ / "re" / "run_000002_tsg.oem");
  std::string line;
  std::getline(oem, line);
  EXPECT_EQ(line, "CCSDS_OEM_VERS = 2.0");
}

TEST_F(CampaignCliTest, BadCampaignFlagsAreInputErrors) {
  EXPECT_EQ(RunCli(Args("a") + " --shard 3/2").exit_code, 2);
  EXPECT_EQ(RunCli(Args("b") + " --governor magic").exit_code, 2);
  ASSERT_EQ(RunCli(Args("c")).exit_code, 0);
  const CliRun again = RunCli(Args("c"));
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.output.find("--resume"), std::string::npos) << again.output;
}

#ifdef LTSG_TEST_MPI
TEST_F(CampaignCliTest, MpirunTwoRanksGivesTheSingleProcessResults) {
  ASSERT_EQ(RunCli(Args("ref")).exit_code, 0);
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const CliRun r = RunCommand(std::string(LTSG_MPIEXEC) + " -np 2 --oversubscribe " +
                              LTSG_CLI_PATH + " " + Args("mpi") + " --mpi");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(SummaryHash(dir_ / "mpi"), SummaryHash(dir_ / "ref"));
  EXPECT_TRUE(fs::exists(dir_ / "mpi" / "shard-1-of-2" / "summary.json"));
}

TEST_F(CampaignCliTest, MpirunDatasetIsByteIdenticalToOneProcess) {
  const std::string args = "dataset " + Leo() + " --trajectories 4 --quiet --seed 2 " +
                           "--set mission.duration_periods=0.5 --out ";
  ASSERT_EQ(RunCli(args + (dir_ / "one.h5").string()).exit_code, 0);
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const CliRun r = RunCommand(std::string(LTSG_MPIEXEC) + " -np 2 --oversubscribe " +
                              LTSG_CLI_PATH + " " + args + (dir_ / "mpi.h5").string() + " --mpi");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(bytes(dir_ / "mpi.h5"), bytes(dir_ / "one.h5"));
  EXPECT_FALSE(fs::exists(dir_ / "mpi.h5.parts"));
}
#endif

}  // namespace
}  // namespace ltsg

namespace ltsg {
namespace {

// The learning pipeline end to end at toy size: dataset -> sharded grid search with 2-fold CV ->
// final training (2 epochs) -> the hybrid governor flying with the result.
class LearnCliTest : public CliTest {
 protected:
  std::string Model() {
    const std::string data = (dir_ / "data.h5").string();
    const std::string model = (dir_ / "models" / "leo").string();
    CliRun r =
        RunCli("dataset " + Leo() + " --trajectories 6 --jobs 2 --seed 4 --quiet --out " + data);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const std::string cfg = Write("train.toml",
                                  "[training]\nmax_epochs = 2\nverify_windows = 20\n"
                                  "[far]\nhidden = 8\n[near]\nhidden = 8\n[initial]\nhidden = 8\n");
    const std::string grid = Write("grid.toml",
                                   "hidden = [4, 8]\ndropout = [0.1]\nbatch = [256]\n"
                                   "learning_rate = [1e-2]\neta = [1.0]\n");
    const std::string args = "train --data " + data + " --scenario " + Leo() + " --config " + cfg +
                             " --grid " + grid + " --folds 2 --jobs 2 --out " + model;
    r = RunCli(args + " --shard 0/2");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("grid records present"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(model + "/model.json"));
    r = RunCli(args + " --shard 1/2 --resume");  // the last shard trains the final models
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("selects"), std::string::npos) << r.output;
    // Resuming the search with another network or another grid: the finished model is another
    // training's (refused without --force); with --force the old grid records are refused.
    const std::string mlp = Write("train_mlp.toml",
                                  "[training]\nmax_epochs = 2\narchitecture = \"mlp\"\n"
                                  "[far]\nhidden = 8\n[near]\nhidden = 8\n[initial]\nhidden = 8\n");
    const std::string base =
        "train --data " + data + " --scenario " + Leo() + " --folds 2 --out " + model;
    r = RunCli(base + " --config " + mlp + " --grid " + grid + " --resume");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("holds a model of another training"), std::string::npos) << r.output;
    r = RunCli(base + " --config " + mlp + " --grid " + grid + " --resume --force");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("grid record of another search"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("initial-00000.json"), std::string::npos) << r.output;
    const std::string grid2 = Write("grid2.toml",
                                    "hidden = [4, 8]\ndropout = [0.2]\nbatch = [256]\n"
                                    "learning_rate = [1e-2]\neta = [1.0]\n");
    r = RunCli(base + " --config " + cfg + " --grid " + grid2 + " --resume --force");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("the grid changed"), std::string::npos) << r.output;
    return model;
  }
};

TEST_F(LearnCliTest, TrainThenFlyTheHybridGovernorNextToTheTsg) {
  const std::string model = Model();
  for (const char* f :
       {"model.json", "initial.h5", "far.h5", "near.h5", "training.md", "history.json"})
    EXPECT_TRUE(fs::exists(model + "/" + f)) << f;
  std::ifstream in(model + "/model.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["scenario"], "leo");
  EXPECT_EQ(j["features"], "physics");
  EXPECT_EQ(j["phases"].size(), 3u);
  EXPECT_EQ(j["phases"][1]["window"], 2);
  const std::string out = (dir_ / "fly").string();
  const CliRun r =
      RunCli("simulate " + Leo() + " --governor ltsg,tsg --models " + model + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("comparison (same initial state)"), std::string::npos) << r.output;
  std::ifstream s(out + "/ltsg/summary.json");
  const auto sj = nlohmann::json::parse(s);
  EXPECT_EQ(sj["governor"], "ltsg");
  EXPECT_EQ(sj["violations"], 0);  // whatever the toy network predicts, verification keeps it safe
  EXPECT_TRUE(fs::exists(out + "/tsg/summary.json"));

  // The report of that comparison: report.md with both governors and the paper's rows, figures.
  CliRun rep = RunCli("report " + out);
  ASSERT_EQ(rep.exit_code, 0) << rep.output;
  std::ifstream md(out + "/report.md");
  const std::string report((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  for (const char* row : {"| ltsg (ours) | 1 |", "| tsg (ours) | 1 |", "| L-TSG (paper) |"})
    EXPECT_NE(report.find(row), std::string::npos) << row << "\n" << report;
  for (const char* f :
       {"trajectories_vnb", "relative_state", "constraints", "control_and_time_shift"})
    EXPECT_GT(fs::file_size(out + "/figures/" + f + ".png"), 10000u) << f;
  EXPECT_EQ(RunCli("report " + (dir_ / "nothing").string()).exit_code, 2);

  // A model of another scenario, a missing one and a truncated one: exit 3 naming the file.
  CliRun bad = RunCli("simulate " + testing::SourcePath("scenarios/molniya.toml") +
                      " --governor ltsg --models " + model + " --out " + out + "2");
  EXPECT_EQ(bad.exit_code, 3) << bad.output;
  EXPECT_NE(bad.output.find("scenario_hash"), std::string::npos) << bad.output;
  bad = RunCli("simulate " + Leo() + " --governor ltsg --models " + (dir_ / "nope").string());
  EXPECT_EQ(bad.exit_code, 3) << bad.output;
  fs::resize_file(model + "/near.h5", 100);
  bad = RunCli("simulate " + Leo() + " --governor ltsg --models " + model);
  EXPECT_EQ(bad.exit_code, 3) << bad.output;
  EXPECT_NE(bad.output.find("near.h5"), std::string::npos) << bad.output;
}

// The ablation's current-state MLP through the same commands (scripts/ablation.sh).
TEST_F(LearnCliTest, TheMlpAblationTrainsAndFlies) {
  const std::string data = (dir_ / "data.h5").string();
  const std::string model = (dir_ / "models" / "mlp").string();
  const std::string w1 = " --set learning.window_far=1 --set learning.window_near=1";
  CliRun r =
      RunCli("dataset " + Leo() + " --trajectories 6 --jobs 2 --seed 4 --quiet --out " + data);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string cfg =
      Write("mlp.toml",
            "[training]\narchitecture = \"mlp\"\nmax_epochs = 2\nverify_windows = 20\n"
            "[far]\nhidden = 8\n[near]\nhidden = 8\n[initial]\nhidden = 8\n");
  r = RunCli("train --data " + data + " --scenario " + Leo() + " --config " + cfg +
             " --jobs 2 --quiet --out " + model + w1);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(model + "/model.json");
  const auto j = nlohmann::json::parse(in);
  for (const auto& p : j["phases"]) {
    EXPECT_EQ(p["architecture"]["type"], "mlp");
    EXPECT_EQ(p["window"], 1);
  }
  const std::string out = (dir_ / "fly").string();
  r = RunCli("simulate " + Leo() + " --governor ltsg --models " + model + " --out " + out + w1);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream s(out + "/summary.json");  // one governor: no subdirectory
  EXPECT_EQ(nlohmann::json::parse(s)["violations"], 0);
  // Without the overrides the scenario wants w = 2 / 3: a model error naming the window.
  r = RunCli("simulate " + Leo() + " --governor ltsg --models " + model + " --out " + out + "2");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("window"), std::string::npos) << r.output;
  const std::string bad = Write("bad_arch.toml", "[training]\narchitecture = \"gru\"\n");
  r = RunCli("train --data " + data + " --scenario " + Leo() + " --config " + bad + " --out " +
             model);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("training.architecture"), std::string::npos) << r.output;
}

TEST_F(LearnCliTest, ThePlusVbarLearnedGovernorDocksWithAModelTrainedByTheNormalCommands) {
  const std::string scenario = testing::SourcePath("scenarios/leo_plus_vbar.toml");
  const std::string data = (dir_ / "pv.h5").string();
  const std::string model = (dir_ / "models" / "pv").string();
  CliRun r =
      RunCli("dataset " + scenario + " --trajectories 6 --jobs 2 --seed 4 --quiet --out " + data);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string cfg = Write("pv.toml",
                                "[training]\nmax_epochs = 20\nverify_windows = 50\n"
                                "[far]\nhidden = 8\n[near]\nhidden = 8\n[initial]\nhidden = 8\n");
  r = RunCli("train --data " + data + " --scenario " + scenario + " --config " + cfg +
             " --jobs 2 --out " + model);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream m(model + "/model.json");
  const auto mj = nlohmann::json::parse(m);
  for (const auto& p : mj["phases"])  // the labels are +V-bar shifts: t_back >= 0
    EXPECT_GE(p["normalization"]["min_s"].get<double>(), 0.0);
  const std::string out = (dir_ / "fly").string();
  r = RunCli("simulate " + scenario + " --governor ltsg,tsg --models " + model + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* g : {"ltsg", "tsg"}) {
    std::ifstream s(out + "/" + g + "/summary.json");
    const auto j = nlohmann::json::parse(s);
    EXPECT_EQ(j["status"], "success") << g << r.output;
    EXPECT_EQ(j["violations"], 0) << g;
    EXPECT_EQ(j["assurance"], "verified") << g;
  }
}

TEST_F(LearnCliTest, TrainingOnTheDatasetOfAnotherScenarioIsADatasetError) {
  const std::string data = (dir_ / "m.h5").string();
  const std::string molniya = testing::SourcePath("scenarios/molniya.toml");
  CliRun r = RunCli("dataset " + molniya +
                    " --trajectories 2 --quiet --set mission.duration_periods=0.2 --out " + data);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunCli("train --data " + data + " --scenario " + Leo() + " --out " + (dir_ / "x").string());
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("scenario_hash"), std::string::npos) << r.output;
  const std::string cfg = Write("bad.toml", "[training]\nmax_epoch = 3\n");
  r = RunCli("train --data " + data + " --scenario " + molniya + " --config " + cfg +
             " --set mission.duration_periods=0.2 --out " + (dir_ / "x").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("training.max_epoch"), std::string::npos) << r.output;
}

// `ltsg learn` at toy size on an orbit of no scenario file: the budget sizes the dataset (at its
// floor of 20 trajectories), one DAgger round, the evaluation and learn.md; then what a user
// does next: rerun it, resume it, change an argument, interrupt it, point it at a directory of
// something else.
TEST_F(LearnCliTest, LearnInOneCommandResumesAndOwnsItsOutputs) {
  const std::string sso = Write("sso.toml", [&] {
    std::string t = LeoText();
    auto set = [&t](const std::string& key, const std::string& line) {
      const auto at = t.find("\n" + key + " = ");
      ASSERT_NE(at, std::string::npos) << key;
      t.replace(at + 1, t.find('\n', at + 1) - at - 1, line);
    };
    set("name", "name = \"sso\"");
    set("a_km", "a_km = 6878.137");  // 500 km, 97.4 deg
    set("i_rad", "i_rad = 1.7");
    set("raan_rad", "raan_rad = 0.3");
    set("nu0_rad", "nu0_rad = 1.0");
    set("dr_eci_km", "dr_vnb_km = [-35.0, 0.5, 0.0]");
    set("dv_eci_km_s", "dv_vnb_km_s = [-0.003, 0.0, -0.006]");
    return t;
  }());
  const std::string cfg = Write("toy.toml",
                                "[training]\nmax_epochs = 2\nverify_windows = 20\n"
                                "[far]\nhidden = 8\n[near]\nhidden = 8\n[initial]\nhidden = 8\n");
  auto args = [&](const std::string& out) {
    return "learn " + sso + " --budget-minutes 0.1 --eval-runs 2 --jobs 2 --config " + cfg +
           " --out " + (dir_ / out).string();
  };
  auto text = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  CliRun r = RunCli("learn --help");  // through ltsg-train, like train
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--budget-minutes"), std::string::npos) << r.output;
  r = RunCli(args("ref"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("faster per update than the TSG"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fly it: ltsg simulate " + sso + " --governor ltsg,tsg --models " +
                          (dir_ / "ref").string()),
            std::string::npos)
      << r.output;
  for (const char* f : {"model.json", "far.h5", "training.md", "learn.md"})
    EXPECT_TRUE(fs::exists(dir_ / "ref" / f)) << f;
  const std::string report = text(dir_ / "ref" / "learn.md");
  for (const char* row : {"| docked | 2 / 2 | 2 / 2 |", "| constraint violations | 0 | 0 |",
                          "| dataset | 20 TSG trajectories (from the budget", "| train-1 |",
                          "| relabel-1 |", "| evaluate | 2 runs"})
    EXPECT_NE(report.find(row), std::string::npos) << row << "\n" << report;
  const auto plan = nlohmann::json::parse(text(dir_ / "ref.learn" / "plan.json"));
  EXPECT_EQ(plan["sizes"]["trajectories"], 20);
  EXPECT_EQ(plan["steps"].size(), 6u) << plan.dump();  // probe, dataset, 2 trainings, relabel, eval
  // The model flies the orbit it was made for.
  r = RunCli("simulate " + sso + " --governor ltsg --models " + (dir_ / "ref").string() +
             " --out " + (dir_ / "fly").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(text(dir_ / "fly" / "summary.json"))["violations"], 0);

  // Rerun: refused; resumed: nothing is redone, nothing changes; other arguments: refused.
  const std::string model_json = text(dir_ / "ref" / "model.json");
  r = RunCli(args("ref"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--resume"), std::string::npos) << r.output;
  r = RunCli(args("ref") + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("learn: evaluate done earlier"), std::string::npos) << r.output;
  EXPECT_EQ(text(dir_ / "ref" / "model.json"), model_json);
  r = RunCli(args("ref") + " --resume --trajectories 7");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("arguments.trajectories"), std::string::npos) << r.output;

  // Interrupted once the first round is trained, then resumed: the same model and results.
  const std::string marker = (dir_ / "cut.learn" / "model-0" / "model.json").string();
  r = RunCommand("sh -c '" + std::string(LTSG_CLI_PATH) + " " + args("cut") +
                 " & pid=$!; while [ ! -f " + marker +
                 " ]; do sleep 0.02; done; kill -INT $pid;"
                 " wait $pid; echo rc=$?'");
  EXPECT_NE(r.output.find("rc=130"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rerun the same command with --resume"), std::string::npos) << r.output;
  r = RunCli(args("cut") + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto ref = nlohmann::json::parse(model_json);
  const auto cut = nlohmann::json::parse(text(dir_ / "cut" / "model.json"));
  for (std::size_t p = 0; p < ref["phases"].size(); ++p)
    EXPECT_EQ(cut["phases"][p]["weights_sha256"], ref["phases"][p]["weights_sha256"]) << p;
  auto results = [&](const std::string& dir) {
    return nlohmann::json::parse(
        text(dir_ / (dir + ".learn") / "campaign" / "summary.json"))["results_sha256"];
  };
  EXPECT_EQ(results("cut"), results("ref"));

  // A directory of something else is never replaced without --force.
  fs::create_directories(dir_ / "mine");
  std::ofstream(dir_ / "mine" / "notes.txt") << "keep";
  r = RunCli(args("mine"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("already holds files"), std::string::npos) << r.output;
  EXPECT_EQ(text(dir_ / "mine" / "notes.txt"), "keep");
  r = RunCli("learn " + sso + " --budget-minutes 0 --out " + (dir_ / "x").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--trajectories"), std::string::npos) << r.output;
}

// One model for a family of orbits at toy size (2 training orbits of 10 starts, 2 epochs, 2
// unseen orbits): it flies an orbit of the family that no file holds, refuses one outside or
// warns when asked, and refuses another loop whatever the user asks.
TEST_F(LearnCliTest, AFamilyModelFliesOrbitsOfItsFamilyAndRefusesOthers) {
  const std::string family = testing::SourcePath("families/leo.toml");
  const std::string sso = testing::SourcePath("scenarios/leo_sso.toml");
  const std::string cfg = Write("toy.toml",
                                "[training]\nfeatures = \"orbit\"\nmax_epochs = 2\n"
                                "[far]\nhidden = 8\n[near]\nhidden = 8\n[initial]\nhidden = 8\n");
  const std::string model = (dir_ / "fam").string();
  CliRun r = RunCli("learn " + family + " --budget-minutes 0 --trajectories 20 --eval-runs 4 " +
                    "--eval-orbits 2 --jobs 2 --quiet --config " + cfg + " --out " + model);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("evaluation (2 unseen orbits, 4 runs)"), std::string::npos) << r.output;
  std::ifstream in(dir_ / "fam" / "learn.md");
  const std::string report((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* row : {"on 2 orbits it was never trained on", "| eval-000 |", "| eval-001 |",
                          "| dataset | 2 orbits x 10 TSG trajectories", "| train-1 |"})
    EXPECT_NE(report.find(row), std::string::npos) << row << "\n" << report;
  for (const char* f : {"train-000.toml", "train-001.toml", "eval-000.toml", "eval-001.toml"})
    EXPECT_TRUE(fs::exists(dir_ / "fam.learn" / "orbits" / f)) << f;
  const auto m = nlohmann::json::parse(std::ifstream(dir_ / "fam" / "model.json"));
  EXPECT_EQ(m["features"], "orbit");
  EXPECT_EQ(m["family"]["name"], "leo_family");
  EXPECT_EQ(m["scenario_hash"], m["family"]["hash"]);

  // An orbit of the family in no file: 1200 km, 30 deg.
  const std::string fly = " --governor ltsg --models " + model + " --set chief.a_km=7578.137 ";
  r = RunCli("simulate " + sso + fly + "--set chief.i_rad=0.52 --out " + (dir_ / "in").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir_ / "in" / "summary.json"))["violations"], 0);
  // Outside (2489 km perigee): refused, or flown with a warning when the user says so.
  const std::string outside = " --governor ltsg --models " + model + " --set chief.a_km=8878.137";
  r = RunCli("simulate " + sso + outside + " --out " + (dir_ / "out1").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("family: model of the orbit family \"leo_family\""), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("perigee altitude 2489.35 km is outside the family's [300, 2000] km"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("learning.outside_family=warn"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out1"));
  r = RunCli("simulate " + sso + outside + " --set learning.outside_family=warn --out " +
             (dir_ / "out2").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning:"), std::string::npos) << r.output;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir_ / "out2" / "summary.json"))["violations"], 0);
  // Another cone is another loop: refused even with warn.
  r = RunCli(
      "simulate " + sso + fly +
      "--set constraints.cone_half_angle_deg=25.0 --set learning.outside_family=warn --out " +
      (dir_ / "out3").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("loop hash"), std::string::npos) << r.output;
  // Not in governor files v1; a family trained with the per-orbit features; --set on a family.
  r = RunCli("export-governor " + sso + " --governor ltsg --models " + model + " --out " +
             (dir_ / "gov.ltsg").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("family model"), std::string::npos) << r.output;
  const std::string physics = Write("physics.toml", "[training]\nfeatures = \"physics\"\n");
  r = RunCli("learn " + family + " --budget-minutes 0 --trajectories 20 --config " + physics +
             " --out " + (dir_ / "fam2").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("training.features"), std::string::npos) << r.output;
  r = RunCli("learn " + family + " --set chief.e=0.1 --out " + (dir_ / "fam3").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--set"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace ltsg
