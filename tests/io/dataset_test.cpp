// SPDX-License-Identifier: MIT
#include "ltsg/io/dataset.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "ltsg/common/errors.hpp"
#include "ltsg/digest/sha256.hpp"
#include "ltsg/governor/expert_shadow.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/run/dataset_generation.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/run/training_data.hpp"
#include "ltsg/sim/mission.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::io {
namespace {
using run::CampaignProgress;
using run::CheckDatasetMatchesScenario;
using run::DatasetOptions;
using run::GenerateDataset;

namespace fs = std::filesystem;

std::string Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class DatasetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("ltsg_dataset_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
             std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    sc_ = LoadScenario(testing::SourcePath("scenarios/leo.toml"), {"mission.duration_periods=0.5"});
  }
  void TearDown() override { fs::remove_all(root_); }
  DatasetOptions Options(const std::string& name, int jobs) const {
    DatasetOptions o;
    o.trajectories = 5;
    o.jobs = jobs;
    o.seed = 9;
    o.out_path = (root_ / name).string();
    return o;
  }
  // Expects ReadDataset to fail with a dataset error naming the file and `field`.
  void ExpectRejected(const std::string& path, const std::string& field) const {
    try {
      ReadDataset(path);
      FAIL() << "accepted " << path;
    } catch (const InputError& e) {
      EXPECT_EQ(e.code(), ExitCode::kDataset);
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
  fs::path root_;
  config::Scenario sc_;
};

TEST_F(DatasetTest, FilesAreByteIdenticalWhateverTheThreadsShardsAndInterruptions) {
  ASSERT_TRUE(GenerateDataset(sc_, Options("j1.h5", 1)).assembled);
  ASSERT_TRUE(GenerateDataset(sc_, Options("j2.h5", 2)).assembled);
  DatasetOptions s0 = Options("sh.h5", 1), s1 = s0;
  s0.shard_count = s1.shard_count = 2;
  s1.shard_index = 1;
  EXPECT_FALSE(GenerateDataset(sc_, s0).assembled);  // waits for the other shard
  EXPECT_TRUE(GenerateDataset(sc_, s1).assembled);
  std::atomic<bool> cancel{false};
  DatasetOptions cut = Options("cut.h5", 1);
  const DatasetResult first = GenerateDataset(
      sc_, cut,
      [&](const CampaignProgress& p) {
        if (p.done >= 2) cancel = true;
      },
      &cancel);
  EXPECT_TRUE(first.interrupted);
  EXPECT_FALSE(fs::exists(cut.out_path));
  EXPECT_THROW(GenerateDataset(sc_, cut), InputError);  // parts exist: needs --resume
  cut.resume = true;
  EXPECT_TRUE(GenerateDataset(sc_, cut).assembled);
  const std::string ref = Bytes(root_ / "j1.h5");
  EXPECT_EQ(Bytes(root_ / "j2.h5"), ref);
  EXPECT_EQ(Bytes(root_ / "sh.h5"), ref);
  EXPECT_EQ(Bytes(root_ / "cut.h5"), ref);
  EXPECT_FALSE(fs::exists(root_ / "j1.h5.parts"));
}

TEST_F(DatasetTest, SamplesAreTheTsgUpdatesOfEachTrajectory) {
  ASSERT_TRUE(GenerateDataset(sc_, Options("d.h5", 2)).assembled);
  const Dataset d = ReadDataset((root_ / "d.h5").string());
  EXPECT_EQ(d.trajectories(), 5u);
  EXPECT_EQ(d.scenario_hash, sc_.hash);
  EXPECT_DOUBLE_EQ(d.p_tsg_s, 10.0);
  for (std::size_t t = 0; t < d.trajectories(); ++t) {
    const auto b = static_cast<std::size_t>(d.offset[t]),
               e = static_cast<std::size_t>(d.offset[t + 1]);
    ASSERT_GT(e, b);
    EXPECT_EQ(d.time_s[b], 0.0);
    EXPECT_EQ(d.deputy_eci[b], d.initial_deputy_eci[t]);
    for (std::size_t i = b + 1; i < e; ++i) {
      EXPECT_DOUBLE_EQ(d.time_s[i] - d.time_s[i - 1], 10.0);
      EXPECT_GE(d.t_back_s[i], d.t_back_s[i - 1]);  // t_back never decreases
      EXPECT_NEAR(d.distance_km[i], (Position(d.deputy_eci[i]) - Position(d.chief_eci[i])).norm(),
                  1e-12);
    }
    if (d.success[t]) {
      EXPECT_EQ(d.t_back_s[e - 1], 0.0);
    }
  }
}

// Issue #3: the labels do not depend on the verification procedure, so neither does the file
// (nor the scenario hash that models are checked against).
TEST_F(DatasetTest, EitherVerificationWritesTheSameFile) {
  config::Scenario full =
      LoadScenario(testing::SourcePath("scenarios/leo.toml"),
                   {"mission.duration_periods=0.5", "governor.verification=full"});
  EXPECT_EQ(full.hash, sc_.hash);
  DatasetOptions o = Options("c.h5", 2);
  o.trajectories = 3;
  ASSERT_TRUE(GenerateDataset(sc_, o).assembled);
  o.out_path = (root_ / "f.h5").string();
  ASSERT_TRUE(GenerateDataset(full, o).assembled);
  EXPECT_EQ(Bytes(root_ / "f.h5"), Bytes(root_ / "c.h5"));
}

TEST(DatasetSplit, IsSixtyTwentyTwentyDisjointAndSeeded) {
  const auto a = SplitTrajectories(500, 3), b = SplitTrajectories(500, 3),
             c = SplitTrajectories(500, 4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  std::set<std::size_t> sets[3];
  for (std::size_t i = 0; i < a.size(); ++i) sets[a[i]].insert(i);
  EXPECT_EQ(sets[0].size(), 300u);
  EXPECT_EQ(sets[1].size(), 100u);
  EXPECT_EQ(sets[2].size(), 100u);
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      for (std::size_t t : sets[i]) EXPECT_EQ(sets[j].count(t), 0u);
}

TEST_F(DatasetTest, AScenarioWithFaultsIsRefused) {
  const config::Scenario faulty = LoadScenario(testing::SourcePath("scenarios/leo.toml"),
                                               {"mission.duration_periods=0.5", "faults.j2=true"});
  try {
    GenerateDataset(faulty, Options("f.h5", 1));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kInput);
    EXPECT_NE(std::string(e.what()).find("faults"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(root_ / "f.h5"));
}

TEST_F(DatasetTest, BadFilesAreRejectedNamingTheField) {
  ASSERT_TRUE(GenerateDataset(sc_, Options("good.h5", 2)).assembled);
  const Dataset good = ReadDataset((root_ / "good.h5").string());
  auto write = [&](const std::string& name, Dataset d) {
    const std::string p = (root_ / name).string();
    WriteDataset(d, p);
    return p;
  };
  Dataset v = good;
  v.schema_version = kRelabelledSchemaVersion + 1;
  ExpectRejected(write("newer.h5", v), "schema_version");
  Dataset nan = good;
  nan.chief_eci[3][1] = std::nan("");
  ExpectRejected(write("nan.h5", nan), "/samples");
  Dataset label = good;
  label.t_back_s[4] = 5.0;
  ExpectRejected(write("label.h5", label), "/samples/t_back_s");
  Dataset tampered = good;
  tampered.time_s[2] += 1.0;
  ExpectRejected(write("tampered.h5", tampered), "content_sha256");
  Dataset empty = good;
  empty.trajectory_index.clear();
  empty.split.clear();
  empty.success.clear();
  empty.initial_deputy_eci.clear();
  empty.offset = {0};
  empty.time_s.clear();
  empty.chief_eci.clear();
  empty.deputy_eci.clear();
  empty.t_back_s.clear();
  empty.distance_km.clear();
  empty.phase_s.clear();
  ExpectRejected(write("empty.h5", empty), "empty");
  const std::string random = (root_ / "random.h5").string();
  std::ofstream(random) << std::string(4096, 'x');
  ExpectRejected(random, "not an HDF5 file");
  const std::string bytes = Bytes(root_ / "good.h5");
  const std::string truncated = (root_ / "truncated.h5").string();
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_THROW(ReadDataset(truncated), InputError);
  ExpectRejected((root_ / "missing.h5").string(), "no such file");
  ExpectRejected(root_.string(), "directory");
}

TEST_F(DatasetTest, DeclaredSizesAreCheckedAgainstTheFileBeforeAllocating) {
  // A small file whose /samples/time_s declares 4e9 samples (no storage allocated): refused
  // naming the array and both sizes, not answered with std::bad_alloc.
  ASSERT_TRUE(GenerateDataset(sc_, Options("good.h5", 2)).assembled);
  const fs::path path = root_ / "huge.h5";
  fs::copy_file(root_ / "good.h5", path);
  {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, "/samples/time_s", H5P_DEFAULT), 0);
    const hsize_t dims[1] = {4000000000ULL};
    const hid_t space = H5Screate_simple(1, dims, nullptr);
    const hid_t ds = H5Dcreate2(f, "/samples/time_s", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                                H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(ds, 0);
    H5Dclose(ds);
    H5Sclose(space);
    H5Fclose(f);
  }
  EXPECT_LT(fs::file_size(path), 1u << 20);
  try {
    ReadDataset(path.string());
    ADD_FAILURE() << "a dataset declaring 4e9 samples was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kDataset);
    EXPECT_EQ(e.field(), "/samples/time_s");
    EXPECT_NE(e.reason().find("4000000000 elements"), std::string::npos) << e.what();
  }
}

TEST_F(DatasetTest, AttributesOutsideTheContentHashAreCheckedAgainstTheScenario) {
  ASSERT_TRUE(GenerateDataset(sc_, Options("good.h5", 2)).assembled);
  const Dataset good = ReadDataset((root_ / "good.h5").string());
  EXPECT_NO_THROW(CheckDatasetMatchesScenario(good, sc_));
  auto expect_refused = [&](Dataset d, const char* field) {
    const std::string p = (root_ / (std::string(field).substr(10) + ".h5")).string();
    WriteDataset(d, p);
    const Dataset read = ReadDataset(p);  // its own hash still holds
    try {
      CheckDatasetMatchesScenario(read, sc_);
      ADD_FAILURE() << field << " edited and accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.code(), ExitCode::kDataset);
      EXPECT_EQ(e.field(), field);
    }
  };
  Dataset period = good;
  period.period_s *= 1.01;
  expect_refused(period, "attribute period_s");
  Dataset p_tsg = good;
  p_tsg.p_tsg_s = 1.0;
  expect_refused(p_tsg, "attribute p_tsg_s");
}

// ---- relabelled datasets (DAgger, docs/learning.md "Learning from its own flights") ----

class RelabelTest : public DatasetTest {
 protected:
  void SetUp() override {
    DatasetTest::SetUp();
    // The paper's rule: the states the network's own proposals lead to.
    sc_ = LoadScenario(testing::SourcePath("scenarios/leo.toml"),
                       {"learning.hybrid_extrapolate=false"});
  }
  DatasetOptions Relabel(const std::string& name, int jobs) const {
    DatasetOptions o = Options(name, jobs);
    o.trajectories = 3;
    o.relabel_models = testing::SourcePath("models/leo");
    return o;
  }
};

TEST_F(RelabelTest, LabelsAreTheBisectionFromTheSameStateAndShift) {
  DatasetOptions o = Relabel("r.h5", 2);
  o.trajectories = 2;
  ASSERT_TRUE(GenerateDataset(sc_, o).assembled);
  const Dataset d = ReadDataset(o.out_path);
  ASSERT_TRUE(d.relabel.has_value());
  EXPECT_EQ(d.schema_version, kRelabelledSchemaVersion);
  EXPECT_EQ(d.relabel->model_name, "leo");
  EXPECT_EQ(d.relabel->round, 1);
  EXPECT_EQ(d.relabel->model_sha256,
            digest::Sha256Hex(ReadTextFile(testing::SourcePath("models/leo/model.json"))));
  EXPECT_NE(d.relabel->rule.find("extrapolate=0"), std::string::npos) << d.relabel->rule;
  const run::ScenarioModel flight(sc_);
  const governor::TsgBisection expert(flight.model(), sc_.tsg, flight.certificate());
  long checked = 0, not_the_expert = 0;
  for (std::size_t t = 0; t < d.trajectories(); ++t) {
    const auto b = static_cast<std::size_t>(d.offset[t]);
    const auto e = static_cast<std::size_t>(d.offset[t + 1]);
    EXPECT_EQ(d.t_back_prev_s[b], -d.period_s);
    EXPECT_EQ(d.t_back_s[b], governor::FindInitialShift(flight.model(), 0, d.deputy_eci[b], sc_.tsg,
                                                        flight.certificate())
                                 .t_back_s);
    for (std::size_t i = b + 1; i < e; ++i) {
      // A bisection from nothing but the state and the shift in force: a fresh record.
      governor::VerifiedShift held;
      held.Reset(d.t_back_prev_s[i]);
      const long k = std::lround(d.time_s[i] / sc_.closed_loop.dt_s);
      expert.Update(k, d.deputy_eci[i], &held);
      EXPECT_EQ(held.t_back_s(), d.t_back_s[i]) << "trajectory " << t << ", t = " << d.time_s[i];
      ++checked;
      // The next update starts from the L-TSG's shift, not from the expert's.
      if (i + 1 < e && d.t_back_prev_s[i + 1] != d.t_back_s[i]) ++not_the_expert;
    }
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(not_the_expert, 10) << "the states are not the learned governor's";
}

TEST_F(RelabelTest, TheShadowFliesTheLearnedGovernorUnchanged) {
  const run::ScenarioModel flight(sc_);
  const learn::PredictorModel pm = ReadModel(testing::SourcePath("models/leo"), &sc_);
  const io::TrajectorySamples r =
      run::RelabelTrajectory(sc_, flight.model(), flight.certificate(), pm, 9, 1);
  run::GovernorInstance alone =
      run::MakeGovernor("ltsg", sc_, flight.model(), flight.certificate(), &pm);
  const sim::DispersedStart start =
      sim::DrawFeasibleStart(flight.model(), 0, sc_.deputy_mean, sc_.dispersion, sc_.tsg, 9, 1);
  sim::MissionOptions mo = sc_.mission;
  mo.record_trajectory = true;
  const sim::MissionResult m = sim::RunMission(flight.model(), alone.get(), start.deputy_eci, mo);
  ASSERT_EQ(r.time_s.size(), m.updates.size() + 1);
  for (std::size_t j = 0; j < m.updates.size(); ++j) {
    const sim::TrajectorySample& row = m.trajectory[static_cast<std::size_t>(m.updates[j].step)];
    ASSERT_EQ(r.time_s[j + 1], row.t_s);
    ASSERT_EQ(r.deputy_eci[j + 1], row.deputy) << "t = " << row.t_s;
    ASSERT_EQ(r.t_back_prev_s[j + 1], m.updates[j].t_back_prev_s) << "t = " << row.t_s;
  }
}

TEST_F(RelabelTest, ARoundIsByteIdenticalWhateverTheThreadsShardsAndInterruptions) {
  ASSERT_TRUE(GenerateDataset(sc_, Relabel("j1.h5", 1)).assembled);
  ASSERT_TRUE(GenerateDataset(sc_, Relabel("j2.h5", 2)).assembled);
  DatasetOptions s0 = Relabel("sh.h5", 1), s1 = s0;
  s0.shard_count = s1.shard_count = 2;
  s1.shard_index = 1;
  EXPECT_FALSE(GenerateDataset(sc_, s0).assembled);
  EXPECT_TRUE(GenerateDataset(sc_, s1).assembled);
  const std::string ref = Bytes(root_ / "j1.h5");
  EXPECT_EQ(Bytes(root_ / "j2.h5"), ref);
  EXPECT_EQ(Bytes(root_ / "sh.h5"), ref);
  // Resuming the finished file with another round, or as a TSG dataset, is refused.
  DatasetOptions again = Relabel("j1.h5", 1);
  again.resume = true;
  EXPECT_TRUE(GenerateDataset(sc_, again).already_complete);
  again.round = 2;
  EXPECT_THROW(GenerateDataset(sc_, again), InputError);
  again.round = 1;
  again.relabel_models.clear();
  EXPECT_THROW(GenerateDataset(sc_, again), InputError);
  // The provenance is part of the content: an edited round is found.
  Dataset edited = ReadDataset((root_ / "j1.h5").string());
  edited.relabel->round = 2;
  WriteDataset(edited, (root_ / "edited.h5").string());
  ExpectRejected((root_ / "edited.h5").string(), "content_sha256");
}

TEST_F(RelabelTest, TheUnionKeepsEveryStartInOneSplitAndFold) {
  DatasetOptions tsg = Options("tsg.h5", 2);
  tsg.trajectories = 3;
  ASSERT_TRUE(GenerateDataset(sc_, tsg).assembled);
  ASSERT_TRUE(GenerateDataset(sc_, Relabel("rel.h5", 2)).assembled);
  const Dataset a = ReadDataset(tsg.out_path);
  const Dataset b = ReadDataset((root_ / "rel.h5").string());
  const learn::TrajectoryTable u = run::TrainingTable({a, b}, learn::FeatureSet::kPhysics, -1.0);
  ASSERT_EQ(u.trajectories(), 6u);
  ASSERT_EQ(u.samples(), a.samples() + b.samples());
  for (std::size_t t = 0; t < 3; ++t) {
    EXPECT_EQ(u.start[t], u.start[t + 3]);
    EXPECT_EQ(u.split[t], u.split[t + 3]);
  }
  // Shifts in force: the TSG's previous label there, the L-TSG's own here.
  const std::size_t rel0 = static_cast<std::size_t>(u.offset[3]);
  EXPECT_EQ(u.t_back_prev_s[1], a.t_back_s[0]);
  EXPECT_EQ(u.t_back_prev_s[rel0 + 1], b.t_back_prev_s[1]);
  // Folds group the starts: never a start in two folds.
  const std::vector<int> all = {0, 1, 2, 3, 4, 5};
  const std::vector<int> fold = learn::AssignFolds(all, 2, 3, u.start);
  for (std::size_t t = 0; t < 3; ++t) EXPECT_EQ(fold[t], fold[t + 3]);
  // A start in two splits is refused, naming both files.
  Dataset moved = b;
  moved.split[0] = static_cast<std::uint8_t>((moved.split[0] + 1) % 3);
  try {
    run::TrainingTable({a, moved}, learn::FeatureSet::kPhysics, -1.0);
    ADD_FAILURE() << "a start in two splits was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kDataset);
    EXPECT_NE(std::string(e.what()).find(tsg.out_path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ltsg::io
