// SPDX-License-Identifier: MIT
// Monte Carlo campaigns (SPEC §2 and §5): dispersed runs flown in parallel, one record per
// (run, governor) written atomically, resumable, shardable, and bit-reproducible whatever the
// number of threads, shards or interruptions (wall-clock timings excepted). The directory
// layout and record format are in ltsg/io/campaign_files.hpp.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ltsg/config/scenario.hpp"
#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/io/campaign_files.hpp"
#include "ltsg/io/results_file.hpp"
#include "ltsg/learn/predictor_model.hpp"
#include "ltsg/run/worker_pool.hpp"

namespace ltsg::run {

using config::Scenario;
using record::RunRecord;

/// Per-run files a campaign keeps.
enum class Retain { kNone, kSummary, kFull };
const char* RetainName(Retain r);  ///< "none", "summary", "full"
std::optional<Retain> ParseRetain(const std::string& name);

/// Where kept trajectories go: into results.h5 (kH5) or one CSV per run (kCsv).
enum class TrajectoryFormat { kH5, kCsv };
const char* FormatName(TrajectoryFormat f);  ///< "h5", "csv"
std::optional<TrajectoryFormat> ParseFormat(const std::string& name);

struct CampaignOptions {
  int runs = 100;                                ///< run indices 0 .. runs-1
  std::vector<std::string> governors = {"tsg"};  ///< "tsg", "ltsg", "none"
  std::string models_dir;  ///< model directory of "ltsg" ("" = DefaultModelDir(scenario))
  int jobs = 0;            ///< worker threads; 0: all cores
  std::uint64_t seed = 1;
  int shard_index = 0;  ///< this process runs indices r with r % shard_count == shard_index
  int shard_count = 1;
  std::string out_dir;
  bool resume = false;
  /// Per-run files kept; unset: the manifest's when resuming, else kSummary. Resuming with
  /// another value than the manifest's is refused (the runs so far were kept that way).
  std::optional<Retain> retain;
  /// Where --retain full keeps trajectories: results.h5 (default) or one CSV per run. Resuming
  /// with another value than the manifest's is refused, like retain.
  std::optional<TrajectoryFormat> format;
  std::string command;  ///< recorded in the manifest
};

struct CampaignResult {
  bool complete = false;  ///< every record of this shard exists; aggregates written
  bool interrupted = false;
  int done = 0;
  int total = 0;
  std::string out_dir;
};

/// Flies run `run_index` of `seed` with one governor; fills *trajectory when non-null.
/// Throws InputError when no feasible dispersed start exists within dispersion.max_draws, and
/// Interrupted when `cancel` is set while the start is drawn. "ltsg" needs `predictor_model`.
RunRecord FlyCase(const Scenario& scenario,
                  const governor::ClosedLoopModel& model,
                  const governor::TerminalCertificate* certificate,
                  const std::string& governor,
                  std::uint64_t seed,
                  std::uint64_t run_index,
                  record::TrajectoryTable* trajectory,
                  const learn::PredictorModel* predictor_model = nullptr,
                  const std::atomic<bool>* cancel = nullptr);

/// Runs (or, with resume, continues) a campaign. Calls `progress` after every record (from
/// worker threads, serialized). Stops scheduling new runs when *cancel becomes true; records
/// already written stay valid. Throws InputError for an incompatible existing directory.
CampaignResult RunCampaign(const Scenario& scenario,
                           const CampaignOptions& options,
                           const std::function<void(const Progress&)>& progress = {},
                           const std::atomic<bool>* cancel = nullptr);

/// Joins shard directories of one campaign into out_dir (records copied, aggregates written).
/// Throws InputError if the shards disagree (scenario, seed, runs, governors), overlap, or
/// leave runs missing, and, unless `force`, when out_dir already holds anything (a campaign, a
/// shard, other files). The merge is built beside out_dir and replaces it in one step; when
/// the shards lie inside out_dir (the --mpi layout) it is written in place.
void MergeCampaigns(const std::vector<std::string>& dirs,
                    const std::string& out_dir,
                    bool force = false,
                    const std::string& command = "ltsg merge");

/// Re-flies run K of a campaign directory with each of its governors and compares with the
/// stored records (timings excluded). Returns the fresh records; *identical says whether all
/// deterministic fields match bit for bit. Writes trajectories into out_dir when non-empty.
std::vector<RunRecord> RerunCase(const std::string& dir,
                                 std::uint64_t run_index,
                                 const std::string& out_dir,
                                 bool* identical);

}  // namespace ltsg::run
