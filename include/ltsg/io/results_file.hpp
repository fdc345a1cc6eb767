// SPDX-License-Identifier: MIT
// results.h5: the runs of a simulate or of a campaign in one HDF5 file (docs/results.md): a
// compound table of run records, trajectories as ragged arrays with offsets, ECI states beside
// the relative state in the Chief's rotating VNB frame, `units` and `frame` on every array.
// Also the binary trajectory hash and the staged per-run trajectory files of a campaign.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "ltsg/io/run_record.hpp"
#include "ltsg/record/trajectory_table.hpp"

namespace ltsg::io {

/// `table`, read from `source`, when it is `record`'s trajectory (its TrajectorySha256 is the
/// record's trajectory_sha256); otherwise InputError (exit 4) naming the source and the run: a
/// truncated, edited or foreign trajectory is never used.
record::TrajectoryTable CheckedTrajectory(record::TrajectoryTable table,
                                          const record::RunRecord& record,
                                          const std::string& source);
/// A campaign run's trajectory until results.h5 holds it (runs/<gov>/run_<K>.trajectory.bin):
/// "LTSGTRJ1", the row count (uint64), then the values. Written atomically.
std::filesystem::path StagedTrajectoryPath(const std::filesystem::path& dir,
                                           const std::string& governor,
                                           std::uint64_t run_index);
void WriteStagedTrajectory(const std::filesystem::path& path, const record::TrajectoryTable& table);
/// Throws InputError naming the file on a bad header or size.
record::TrajectoryTable ReadStagedTrajectory(const std::filesystem::path& path);

/// What the root attributes of results.h5 say.
struct ResultsInfo {
  std::string kind;  ///< "mission" (ltsg simulate) or "campaign"
  std::string scenario;
  std::string scenario_hash;
  std::uint64_t seed = 0;
  int runs = 0;  ///< campaign runs (1 for a mission)
  std::vector<std::string> governors;
  std::string retain;          ///< "full" when the trajectories group holds every run's, else the
                               ///< campaign's --retain ("summary", "none") or "csv" (CSV files)
  double mu_km3_s2 = 0.0;      ///< of the rotating VNB frame
  std::string epoch;           ///< scenario.epoch: calendar time of t = 0 ("" = none)
  std::string results_sha256;  ///< ResultsSha256 of the runs table (the writer computes it)
};

/// Writes results.h5 record by record: a temporary file beside `path`, renamed over it by
/// Commit(). Trajectories are appended to chunked, compressed datasets (memory stays bounded by
/// one run). Destroyed without Commit, it removes the temporary.
class ResultsWriter {
 public:
  ResultsWriter(const std::filesystem::path& path, const ResultsInfo& info);
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  /// Adds one record and, when given, its trajectory (whose hash must be the record's).
  /// Errors are IoError naming the file and the free space on its disk.
  void Add(const record::RunRecord& record, const record::TrajectoryTable* trajectory);
  void Commit();

 private:
  void AddUnnamed(const record::RunRecord& record, const record::TrajectoryTable* trajectory);
  void CommitUnnamed();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One row of the runs table as results.h5 holds it, for readers of the file.
struct ResultsRun {
  record::RunRecord record;
  std::int64_t offset = 0;  ///< first trajectory row, or -1 when the trajectory is not kept
  std::int64_t rows = 0;
};

/// A validating reader of results.h5. Every problem is a DatasetError (exit 4) naming the file
/// and the dataset or attribute.
class ResultsFile {
 public:
  explicit ResultsFile(const std::filesystem::path& path);
  ~ResultsFile();
  ResultsFile(ResultsFile&&) noexcept;
  ResultsFile& operator=(ResultsFile&&) noexcept;

  const ResultsInfo& info() const;
  const std::vector<ResultsRun>& runs() const;
  /// Index into runs() of (governor, run_index), or -1.
  long Find(const std::string& governor, std::uint64_t run_index) const;
  /// The trajectory of runs()[i]; throws InputError when it is not kept.
  record::TrajectoryTable Trajectory(std::size_t i) const;
  /// Every check of `ltsg inspect`: schema, shapes, offsets, attributes, and each kept
  /// trajectory's hash against its record. Returns a human-readable description.
  std::string Validate() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// True when `path` is an HDF5 file whose root says format = "ltsg-results".
bool IsResultsFile(const std::filesystem::path& path);

}  // namespace ltsg::io
