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
#include "ltsg/io/sha256.hpp"
#include "ltsg/run/dataset_generation.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::io {
namespace {
using run::CampaignProgress;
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
  Scenario sc_;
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
  Scenario full = LoadScenario(testing::SourcePath("scenarios/leo.toml"),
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
  const Scenario faulty = LoadScenario(testing::SourcePath("scenarios/leo.toml"),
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
  v.schema_version = 2;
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

}  // namespace
}  // namespace ltsg::io
