// SPDX-License-Identifier: MIT
#include "ltsg/run/campaign.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ltsg/common/errors.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/io/results_file.hpp"
#include "ltsg/sim/dispersion.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::io {
using run::CampaignOptions;
using run::CampaignProgress;
using run::CampaignResult;
using run::FlyCase;
using run::MergeCampaigns;
using run::ParseShard;
using run::RerunCase;
using run::Retain;
using run::RunCampaign;
namespace {

namespace fs = std::filesystem;

// Short missions keep the test fast; determinism does not depend on the length.
config::Scenario ShortLeo() {
  return LoadScenario(testing::SourcePath("scenarios/leo.toml"), {"mission.duration_periods=0.25"});
}

std::string ResultsHash(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "summary.json");
  return nlohmann::json::parse(in)["results_sha256"].get<std::string>();
}

class CampaignTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("ltsg_campaign_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
             std::to_string(::getpid()));
    fs::remove_all(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  CampaignOptions Options(const std::string& sub, int jobs) const {
    CampaignOptions o;
    o.runs = 5;
    o.governors = {"tsg", "none"};
    o.jobs = jobs;
    o.seed = 77;
    o.out_dir = (root_ / sub).string();
    return o;
  }
  fs::path root_;
};

TEST_F(CampaignTest, ResultsAreIdenticalWhateverTheThreadsAndShards) {
  const config::Scenario sc = ShortLeo();
  ASSERT_TRUE(RunCampaign(sc, Options("j1", 1)).complete);
  ASSERT_TRUE(RunCampaign(sc, Options("j2", 2)).complete);
  CampaignOptions s0 = Options("s0", 2), s1 = Options("s1", 1);
  s0.shard_count = s1.shard_count = 2;
  s1.shard_index = 1;
  ASSERT_TRUE(RunCampaign(sc, s0).complete);
  ASSERT_TRUE(RunCampaign(sc, s1).complete);
  MergeCampaigns({s0.out_dir, s1.out_dir}, (root_ / "merged").string());
  const std::string h = ResultsHash((root_ / "j1").string());
  EXPECT_EQ(ResultsHash((root_ / "j2").string()), h);
  EXPECT_EQ(ResultsHash((root_ / "merged").string()), h);
  EXPECT_NE(ResultsHash(s0.out_dir), h);  // a shard alone is a different result set
}

TEST_F(CampaignTest, MpcResultsAreIdenticalWhateverTheThreadsAndBindTheMpcSection) {
  const config::Scenario sc = ShortLeo();
  CampaignOptions o1 = Options("m1", 1), o2 = Options("m2", 2);
  o1.governors = o2.governors = {"tsg", "mpc"};
  ASSERT_TRUE(RunCampaign(sc, o1).complete);
  ASSERT_TRUE(RunCampaign(sc, o2).complete);
  EXPECT_EQ(ResultsHash(o1.out_dir), ResultsHash(o2.out_dir));
  std::ifstream in(fs::path(o1.out_dir) / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["governors"]["mpc"]["lp_solves"].get<long>() > 0, true);
  // [mpc] is outside the scenario hash but decides the runs: a resume under other MPC keys is
  // another campaign.
  const config::Scenario other =
      LoadScenario(testing::SourcePath("scenarios/leo.toml"),
                   {"mission.duration_periods=0.25", "mpc.tracking_m_s_per_km=0.3"});
  EXPECT_EQ(other.hash, sc.hash);
  EXPECT_NE(other.mpc_hash, sc.mpc_hash);
  o1.resume = true;
  EXPECT_THROW(RunCampaign(other, o1), InputError);
}

TEST_F(CampaignTest, ResumeAfterAnInterruptionLosesAndDuplicatesNothing) {
  const config::Scenario sc = ShortLeo();
  ASSERT_TRUE(RunCampaign(sc, Options("ref", 2)).complete);
  std::atomic<bool> cancel{false};
  CampaignOptions o = Options("cut", 1);
  const CampaignResult first = RunCampaign(
      sc, o,
      [&](const CampaignProgress& p) {
        if (p.done >= 3) cancel = true;
      },
      &cancel);
  EXPECT_TRUE(first.interrupted);
  EXPECT_FALSE(first.complete);
  EXPECT_FALSE(fs::exists(fs::path(o.out_dir) / "summary.json"));
  // A half-written temporary (as a kill -9 would leave) must not confuse the resume.
  std::ofstream(fs::path(o.out_dir) / "runs" / "tsg" / ".run_000004.json.tmp.999") << "{";
  o.resume = true;
  int resumed = -1;
  const CampaignResult second =
      RunCampaign(sc, o, [&](const CampaignProgress& p) { resumed = p.resumed; });
  EXPECT_TRUE(second.complete);
  EXPECT_GE(resumed, 3);
  EXPECT_EQ(ResultsHash(o.out_dir), ResultsHash((root_ / "ref").string()));
}

TEST_F(CampaignTest, IncompatibleDirectoriesAreRejected) {
  const config::Scenario sc = ShortLeo();
  CampaignOptions o = Options("a", 2);
  o.runs = 2;
  ASSERT_TRUE(RunCampaign(sc, o).complete);
  EXPECT_THROW(RunCampaign(sc, o), InputError);  // exists, no --resume
  o.resume = true;
  o.seed = 78;
  try {
    RunCampaign(sc, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("manifest.json: seed"), std::string::npos) << e.what();
  }
  // Merging a shard with itself is an overlap; one shard of two leaves runs missing.
  EXPECT_THROW(MergeCampaigns({o.out_dir, o.out_dir}, (root_ / "m").string()), InputError);
  CampaignOptions half = Options("half", 1);
  half.runs = 2;
  half.shard_count = 2;
  ASSERT_TRUE(RunCampaign(sc, half).complete);
  try {
    MergeCampaigns({half.out_dir}, (root_ / "m2").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
}

// Issue #3: the verification procedure changes the cost of a run, never its trajectory. A
// campaign directory still holds one procedure only, since its timings depend on it.
TEST_F(CampaignTest, EitherVerificationFliesTheSameRuns) {
  // Long enough to reach the phase where the certificate accepts early (~0.4 periods).
  const std::string duration = "mission.duration_periods=0.6";
  const config::Scenario certified =
      LoadScenario(testing::SourcePath("scenarios/leo.toml"), {duration});
  const config::Scenario full = LoadScenario(testing::SourcePath("scenarios/leo.toml"),
                                             {duration, "governor.verification=full"});
  EXPECT_EQ(full.hash, certified.hash);
  CampaignOptions oc = Options("certified", 2), of = Options("full", 2);
  oc.runs = of.runs = 3;
  oc.governors = of.governors = {"tsg"};
  ASSERT_TRUE(RunCampaign(certified, oc).complete);
  ASSERT_TRUE(RunCampaign(full, of).complete);
  for (int k = 0; k < 3; ++k) {
    const std::string run = "runs/tsg/run_00000" + std::to_string(k) + ".json";
    const record::RunRecord c = ReadRunRecord((fs::path(oc.out_dir) / run).string());
    const record::RunRecord f = ReadRunRecord((fs::path(of.out_dir) / run).string());
    EXPECT_FALSE(c.trajectory_sha256.empty());
    EXPECT_EQ(c.trajectory_sha256, f.trajectory_sha256) << run;
    EXPECT_EQ(c.delta_v_km_s, f.delta_v_km_s) << run;
    EXPECT_EQ(c.predictions, f.predictions) << run;  // same verdicts, so the same searches
    EXPECT_LT(c.prediction_steps, f.prediction_steps) << run;
  }
  oc.resume = true;
  oc.out_dir = of.out_dir;
  try {
    RunCampaign(certified, oc);
    FAIL() << "resumed a full-verification campaign with certified verification";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("verification"), std::string::npos) << e.what();
  }
}

TEST_F(CampaignTest, StoredInitialStateIsTheStateFlownAndRerunReproducesIt) {
  const config::Scenario sc = ShortLeo();
  CampaignOptions o = Options("full", 2);
  o.runs = 3;
  o.retain = Retain::kFull;
  ASSERT_TRUE(RunCampaign(sc, o).complete);
  const record::RunRecord r =
      ReadRunRecord((fs::path(o.out_dir) / "runs/tsg/run_000002.json").string());
  // The first trajectory row (results.h5) holds the Deputy state actually integrated.
  const io::ResultsFile results(fs::path(o.out_dir) / "results.h5");
  const long i2 = results.Find("tsg", 2);
  ASSERT_GE(i2, 0);
  const record::TrajectoryTable traj = results.Trajectory(static_cast<std::size_t>(i2));
  ASSERT_GT(traj.rows(), 0u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(traj.row(0)[7 + i], r.deputy_eci[i]) << i;
  EXPECT_EQ(record::TrajectorySha256(traj), r.trajectory_sha256);
  EXPECT_FALSE(fs::exists(io::StagedTrajectoryPath(o.out_dir, "tsg", 2)));
  // And it is the dispersed draw of (seed, run index).
  const auto& model = testing::ShippedModel("leo");
  const sim::DispersedStart d =
      sim::DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion, sc.tsg, o.seed, 2);
  EXPECT_EQ(d.deputy_eci, r.deputy_eci);
  EXPECT_EQ(d.relative_eci, r.relative_eci);
  bool identical = false;
  const auto fresh = RerunCase(o.out_dir, 2, "", &identical);
  EXPECT_TRUE(identical);
  EXPECT_EQ(fresh.front().trajectory_sha256, r.trajectory_sha256);
}

TEST_F(CampaignTest, ShardsMergeIntoOneResultsFileWithEveryTrajectory) {
  const config::Scenario sc = ShortLeo();
  CampaignOptions s0 = Options("s0", 2), s1 = Options("s1", 1), whole = Options("whole", 2);
  for (CampaignOptions* o : {&s0, &s1, &whole}) {
    o->runs = 3;
    o->retain = Retain::kFull;
  }
  s0.shard_count = s1.shard_count = 2;
  s1.shard_index = 1;
  ASSERT_TRUE(RunCampaign(sc, s0).complete);
  ASSERT_TRUE(RunCampaign(sc, s1).complete);
  ASSERT_TRUE(RunCampaign(sc, whole).complete);
  const std::string merged = (root_ / "merged").string();
  MergeCampaigns({s0.out_dir, s1.out_dir}, merged);
  const ResultsFile m(fs::path(merged) / "results.h5"), w(fs::path(whole.out_dir) / "results.h5");
  EXPECT_EQ(m.info().retain, "full");
  EXPECT_EQ(m.info().results_sha256, ResultsHash(whole.out_dir));
  ASSERT_EQ(m.runs().size(), 6u);  // 3 runs x (tsg, none)
  for (std::size_t i = 0; i < m.runs().size(); ++i) {
    const record::RunRecord& r = m.runs()[i].record;
    const long j = w.Find(r.governor, r.run_index);
    ASSERT_GE(j, 0);
    EXPECT_EQ(DeterministicJson(r),
              DeterministicJson(w.runs()[static_cast<std::size_t>(j)].record));
    // Bit for bit (NaN included, hence the hash rather than ==).
    EXPECT_EQ(record::TrajectorySha256(m.Trajectory(i)),
              record::TrajectorySha256(w.Trajectory(static_cast<std::size_t>(j))))
        << i;
    EXPECT_EQ(record::TrajectorySha256(m.Trajectory(i)), r.trajectory_sha256) << i;
  }
  EXPECT_NO_THROW(m.Validate());
  // Every update's time travels in the records: percentiles over all of them.
  std::ifstream in(fs::path(merged) / "summary.json");
  const nlohmann::json g = nlohmann::json::parse(in)["governors"]["tsg"];
  const nlohmann::json& q = g["update_time_s_percentiles"];
  ASSERT_TRUE(q.is_object()) << g.dump();
  EXPECT_LE(q["p50"].get<double>(), q["p95"].get<double>());
  EXPECT_LE(q["p95"].get<double>(), q["p99"].get<double>());
  EXPECT_LE(q["p99"].get<double>(), 1.01 * q["max"].get<double>());
  EXPECT_EQ(q["max"], g["update_time_max_s"]);
  const record::RunRecord r0 = ReadRunRecord(RecordPath(merged, "tsg", 0).string());
  EXPECT_EQ(r0.update_time_histogram.count(), r0.active_updates);
  EXPECT_EQ(ParseRunRecord(RunRecordFileText(r0), "copy").update_time_histogram.bins(),
            r0.update_time_histogram.bins());
  nlohmann::json bad = nlohmann::json::parse(RunRecordFileText(r0));
  bad["update_time_histogram"] = {{-1, 2}};
  try {
    ParseRunRecord(bad.dump(), "bad.json");
    FAIL() << "a negative histogram bin was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "update_time_histogram") << e.what();
  }
}

TEST_F(CampaignTest, FaultCampaignsAreReproducibleAndKeepTheirFaults) {
  // Full-length missions: the shipped models are tied to the scenario hash, which the mission
  // length is part of (the faults are not).
  const config::Scenario sc = LoadScenario(
      testing::SourcePath("scenarios/leo.toml"),
      {"faults.j2=true", "faults.nav_position_sigma_km=1e-3", "faults.nav_velocity_sigma_km_s=1e-6",
       "faults.thrust_misalignment_deg=1.0", "faults.tighten_cone_deg=1.0"});
  CampaignOptions o = Options("f1", 1);
  o.runs = 2;
  o.governors = {"tsg", "ltsg"};  // the shipped models load: [faults] is not in their hash
  ASSERT_TRUE(RunCampaign(sc, o).complete);
  CampaignOptions o2 = o;
  o2.jobs = 2;
  o2.out_dir = (root_ / "f2").string();
  ASSERT_TRUE(RunCampaign(sc, o2).complete);
  EXPECT_EQ(ResultsHash(o.out_dir), ResultsHash(o2.out_dir));
  // The faults change the flown runs.
  CampaignOptions nominal = o;
  nominal.out_dir = (root_ / "nominal").string();
  ASSERT_TRUE(
      RunCampaign(LoadScenario(testing::SourcePath("scenarios/leo.toml")), nominal).complete);
  EXPECT_NE(ResultsHash(o.out_dir), ResultsHash(nominal.out_dir));
  std::ifstream in(fs::path(o.out_dir) / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["faults_hash"], sc.faults_hash);
  EXPECT_TRUE(summary["governors"]["tsg"].contains("max_h1"));
  EXPECT_DOUBLE_EQ(summary["governors"]["tsg"]["fallback_rate"].get<double>(), 1.0);
  EXPECT_LT(summary["governors"]["ltsg"]["fallback_rate"].get<double>(), 1.0);
  // Resuming with other faults is refused, and so is a dataset under faults.
  const config::Scenario other =
      LoadScenario(testing::SourcePath("scenarios/leo.toml"), {"faults.j2=true"});
  o.resume = true;
  try {
    RunCampaign(other, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("faults_hash"), std::string::npos) << e.what();
  }
  bool identical = false;
  RerunCase(o.out_dir, 1, "", &identical);
  EXPECT_TRUE(identical);
}

TEST_F(CampaignTest, ResumeRefusesAnotherHybridRule) {
  // The hybrid rule is outside the scenario hash but decides the L-TSG's runs.
  const config::Scenario sc = LoadScenario(testing::SourcePath("scenarios/leo.toml"));
  CampaignOptions o = Options("h", 1);
  o.runs = 1;
  o.governors = {"ltsg"};
  ASSERT_TRUE(RunCampaign(sc, o).complete);
  const config::Scenario other = LoadScenario(testing::SourcePath("scenarios/leo.toml"),
                                              {"learning.hybrid_extrapolate=false"});
  EXPECT_EQ(other.hash, sc.hash);
  o.resume = true;
  try {
    RunCampaign(other, o);
    FAIL() << "resumed with another hybrid rule";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hybrid_rule"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(RunCampaign(sc, o).complete);  // the same rule resumes
}

TEST(CampaignShard, ParsesAndRejects) {
  int i = 0, m = 0;
  ParseShard("2/5", &i, &m);
  EXPECT_EQ(i, 2);
  EXPECT_EQ(m, 5);
  for (const char* bad : {"5/5", "-1/2", "1", "a/b", "1/0", "1/2x"}) {
    EXPECT_THROW(ParseShard(bad, &i, &m), InputError) << bad;
  }
}

}  // namespace
}  // namespace ltsg::io

namespace ltsg::io {
namespace {

// Inputs found by the fuzzers (fuzz/): each must give an InputError, never a crash or UB.
TEST(CampaignRecord, FuzzerFindingsAreRejectedCleanly) {
  for (const char* name : {"record_float_index.json"}) {
    const std::string path = testing::SourcePath(std::string("tests/io/regressions/") + name);
    EXPECT_THROW(ReadRunRecord(path), InputError) << name;
  }
  EXPECT_THROW(ParseRunRecord(R"({"schema_version": 1, "run_index": 6.6e92})", "x.json"),
               InputError);
  EXPECT_THROW(ParseRunRecord(R"({"schema_version": 1e300})", "x.json"), InputError);
  EXPECT_THROW(ParseRunRecord("[1, 2]", "x.json"), InputError);
  EXPECT_THROW(ParseRunRecord("", "x.json"), InputError);
}

}  // namespace
}  // namespace ltsg::io
