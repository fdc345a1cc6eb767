// SPDX-License-Identifier: MIT
#include "ltsg/io/results_file.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "ltsg/common/errors.hpp"
#include "ltsg/digest/sha256.hpp"
#include "ltsg/io/results.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::io {
namespace {

namespace fs = std::filesystem;

// A synthetic trajectory: a Deputy 1 km behind a circular Chief, closing at 1 m/s.
std::vector<sim::TrajectorySample> Samples(std::size_t n) {
  std::vector<sim::TrajectorySample> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    const double w = 1.1e-3, r = 6778.0, s = w * r;
    sim::TrajectorySample& x = v[i];
    x.t_s = t;
    x.chief << r * std::cos(w * t), r * std::sin(w * t), 0, -s * std::sin(w * t),
        s * std::cos(w * t), 0;
    x.deputy = x.chief;
    x.deputy.head<3>() -= (1.0 - 1e-3 * t) * x.chief.tail<3>().normalized();
    x.virtual_target = x.chief;
    x.u_km_s2 << 1e-6 * t, 0, -1e-6;
    x.t_back_s = 100.0 - t;
    x.h = {-0.5, -1e-5, i == 3 ? std::numeric_limits<double>::quiet_NaN() : -1e-4};
  }
  return v;
}

record::RunRecord Record(const std::string& gov,
                         std::uint64_t k,
                         const record::TrajectoryTable* t) {
  record::RunRecord r;
  r.governor = gov;
  r.run_index = k;
  r.seed = 9;
  r.scenario_hash = "abc";
  r.status = k == 1 ? sim::MissionStatus::kNotDocked : sim::MissionStatus::kSuccess;
  r.message = k == 1 ? "end state outside the thresholds \"x\"" : "";
  r.success = k != 1;
  r.violations = static_cast<long>(k);
  r.certified_predictions = 40 + static_cast<long>(k);
  r.max_h1 = -0.25;
  r.dock_time_s = k == 1 ? std::nullopt : std::optional<double>(1234.5);
  r.delta_v_km_s = 1.25;
  r.relative_eci << 1, 2, 3, 4, 5, 6;
  r.update_time_mean_s = 1e-4;
  if (t != nullptr) r.trajectory_sha256 = record::TrajectorySha256(*t);
  return r;
}

class ResultsFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ltsg_results_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  ResultsInfo Info() const {
    ResultsInfo info;
    info.kind = "campaign";
    info.scenario = "synthetic";
    info.scenario_hash = "abc";
    info.seed = 9;
    info.runs = 2;
    info.governors = {"tsg", "ltsg"};
    info.retain = "full";
    info.mu_km3_s2 = 398600.4418;
    info.results_sha256 = "def";
    return info;
  }
  fs::path dir_;
};

TEST(TrajectoryHash, IsOfTheBinaryValuesAndStreamsLikeTheTable) {
  const auto s = Samples(1000);  // more than one 315-row block
  const record::TrajectoryTable t = record::TableOf(s);
  EXPECT_EQ(record::TrajectorySha256(s), record::TrajectorySha256(t));
  EXPECT_EQ(record::TrajectorySha256(t),
            digest::Sha256Hex(std::string_view(reinterpret_cast<const char*>(t.values.data()),
                                               t.values.size() * sizeof(double))));
  auto changed = s;
  changed[999].deputy[0] = std::nextafter(changed[999].deputy[0], 1e9);  // one ulp
  EXPECT_NE(record::TrajectorySha256(changed), record::TrajectorySha256(s));
  // NaN payloads do not enter the hash.
  auto payload = s;
  std::uint64_t bits = 0x7ff8000000000abcULL;
  std::memcpy(&payload[3].h.h3, &bits, sizeof bits);
  EXPECT_EQ(record::TrajectorySha256(payload), record::TrajectorySha256(s));
  EXPECT_EQ(record::TrajectorySha256(std::vector<sim::TrajectorySample>{}),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

// The CSV's header is made from the column table results.h5 and Python name their arrays from;
// it is the header every trajectory.csv has had (readers of older files keep working).
TEST(TrajectoryCsv, TheHeaderComesFromTheColumnTable) {
  const std::string header = io::TrajectoryCsv(record::TrajectoryTable{});
  EXPECT_EQ(header,
            "t_s,"
            "chief_x_km,chief_y_km,chief_z_km,chief_vx_km_s,chief_vy_km_s,chief_vz_km_s,"
            "deputy_x_km,deputy_y_km,deputy_z_km,deputy_vx_km_s,deputy_vy_km_s,deputy_vz_km_s,"
            "target_x_km,target_y_km,target_z_km,target_vx_km_s,target_vy_km_s,target_vz_km_s,"
            "ux_km_s2,uy_km_s2,uz_km_s2,t_back_s,h1,h2_km_s2,h3_km_s\n");
  EXPECT_EQ(record::CsvColumnNames().size(), static_cast<std::size_t>(record::kTrajectoryColumns));
}

TEST(TrajectoryCsv, OfTheTableIsTheMissionsCsv) {
  sim::MissionResult m;
  m.trajectory = Samples(20);
  EXPECT_EQ(TrajectoryCsv(m), TrajectoryCsv(record::TableOf(m.trajectory)));
  EXPECT_NE(TrajectoryCsv(m).find(",nan\n"), std::string::npos);
}

TEST_F(ResultsFileTest, RoundTripsRecordsAndTrajectories) {
  const record::TrajectoryTable a = record::TableOf(Samples(5000)), b = record::TableOf(Samples(7));
  {
    ResultsWriter w(dir_ / "results.h5", Info());
    w.Add(Record("tsg", 0, &a), &a);
    w.Add(Record("ltsg", 0, &b), &b);
    w.Add(Record("tsg", 1, nullptr), nullptr);  // a record without its trajectory
    w.Commit();
  }
  EXPECT_TRUE(IsResultsFile(dir_ / "results.h5"));
  const ResultsFile f(dir_ / "results.h5");
  EXPECT_EQ(f.info().kind, "campaign");
  EXPECT_EQ(f.info().governors, (std::vector<std::string>{"tsg", "ltsg"}));
  // The writer hashes what it holds: the runs table binds results_sha256, whatever info said.
  EXPECT_NE(f.info().results_sha256, "def");
  std::vector<record::RunRecord> records;
  for (const ResultsRun& run : f.runs()) records.push_back(run.record);
  EXPECT_EQ(f.info().results_sha256, ResultsSha256(records, f.info().governors));
  ASSERT_EQ(f.runs().size(), 3u);
  const record::RunRecord want = Record("tsg", 1, nullptr);
  const record::RunRecord& got = f.runs()[2].record;
  EXPECT_EQ(DeterministicJson(got), DeterministicJson(want));
  EXPECT_FALSE(got.dock_time_s.has_value());
  EXPECT_EQ(got.message, want.message);
  EXPECT_EQ(got.certified_predictions, 41);
  EXPECT_EQ(f.runs()[2].offset, -1);
  EXPECT_EQ(f.Find("ltsg", 0), 1);
  EXPECT_EQ(f.Find("ltsg", 1), -1);
  EXPECT_EQ(f.Trajectory(0).values.size(), a.values.size());
  EXPECT_EQ(record::TrajectorySha256(f.Trajectory(0)),
            record::TrajectorySha256(a));  // NaN included
  EXPECT_EQ(record::TrajectorySha256(f.Trajectory(1)), record::TrajectorySha256(b));
  EXPECT_THROW(f.Trajectory(2), InputError);
  EXPECT_NE(f.Validate().find("every kept trajectory"), std::string::npos);
}

TEST_F(ResultsFileTest, AnUncommittedWriterLeavesNothing) {
  { ResultsWriter w(dir_ / "results.h5", Info()); }
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(ResultsFileTest, ValidateFindsAChangedValue) {
  const record::TrajectoryTable a = record::TableOf(Samples(50));
  {
    ResultsWriter w(dir_ / "results.h5", Info());
    w.Add(Record("tsg", 0, &a), &a);
    w.Commit();
  }
  {  // One Deputy coordinate edited in place, as a careless script would.
    const hid_t file = H5Fopen((dir_ / "results.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t ds = H5Dopen2(file, "trajectories/deputy_eci", H5P_DEFAULT);
    std::vector<double> v(50 * 6);
    ASSERT_GE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
    v[7] += 1e-9;
    ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
    H5Dclose(ds);
    H5Fclose(file);
  }
  try {
    ResultsFile(dir_ / "results.h5").Validate();
    FAIL() << "a changed value was not found";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kDataset);
    EXPECT_NE(std::string(e.what()).find("run 0, tsg"), std::string::npos) << e.what();
  }
}

TEST_F(ResultsFileTest, OtherFilesAreRefusedWithTheirReason) {
  { std::ofstream(dir_ / "text.h5") << "not hdf5"; }
  EXPECT_FALSE(IsResultsFile(dir_ / "text.h5"));
  try {
    ResultsFile f(dir_ / "text.h5");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ResultsFile(dir_ / "missing.h5"), InputError);
  // An HDF5 file of another kind (no format attribute).
  const hid_t f = H5Fcreate((dir_ / "other.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Fclose(f);
  EXPECT_FALSE(IsResultsFile(dir_ / "other.h5"));
  try {
    ResultsFile r(dir_ / "other.h5");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("attribute format"), std::string::npos) << e.what();
  }
}

TEST_F(ResultsFileTest, StagedTrajectoriesRoundTripAndRefuseTruncation) {
  const record::TrajectoryTable a = record::TableOf(Samples(33));
  const fs::path p = dir_ / "run.trajectory.bin";
  WriteStagedTrajectory(p, a);
  EXPECT_EQ(ReadStagedTrajectory(p).values.size(), a.values.size());
  EXPECT_EQ(record::TrajectorySha256(ReadStagedTrajectory(p)), record::TrajectorySha256(a));
  fs::resize_file(p, fs::file_size(p) - 8);
  EXPECT_THROW(ReadStagedTrajectory(p), InputError);
  {
    std::ofstream(p) << "LTSGTRJ1";  // header cut short
  }
  EXPECT_THROW(ReadStagedTrajectory(p), InputError);
}

}  // namespace
}  // namespace ltsg::io
