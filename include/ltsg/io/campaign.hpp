// SPDX-License-Identifier: MIT
// Monte Carlo campaigns (issue #4, SPEC §2 and §5): dispersed runs flown in parallel, one record
// per (run, governor) written atomically, resumable, shardable, and bit-reproducible whatever the
// number of threads, shards or interruptions (wall-clock timings excepted).
//
// Layout of a campaign directory:
//   manifest.json          what was run (scenario hash, seed, runs, governors, shard), program
//   config.resolved.toml   the scenario as resolved (rerun reads it)
//   runs/<gov>/run_<K>.json          per-run record (kept unless --retain none)
//   runs/<gov>/run_<K>.trajectory.csv  with --retain full
//   runs.csv  failures.csv  summary.json   aggregates, written when every run is done
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/io/scenario_config.hpp"
#include "ltsg/learn/predictor_model.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::io {

enum class Retain { kNone, kSummary, kFull };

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
  std::string command;  ///< recorded in the manifest
};

/// The outcome of one (run, governor): what runs.csv and summary.json are made of.
struct RunRecord {
  std::uint64_t run_index = 0;
  std::uint64_t seed = 0;
  std::string governor;
  std::string scenario_hash;  ///< of the scenario flown: resume checks it against the manifest
  int draws = 0;
  int rejected = 0;
  State relative_eci = State::Zero();  ///< dispersed X_d(t0) - X_c(t0)
  State deputy_eci = State::Zero();    ///< X_d(t0) flown
  std::string status;
  std::string message;
  bool success = false;
  int violations = 0;
  std::optional<double> max_h1, max_h2_km_s2, max_h3_km_s;
  double delta_v_km_s = 0.0;
  std::optional<double> dock_time_s;
  double t_back_initial_s = 0.0;
  double final_distance_km = 0.0;
  double final_rel_speed_km_s = 0.0;
  int active_updates = 0;
  int bisection_updates = 0;
  long predictions = 0;
  long prediction_steps = 0;
  long learned_verified = 0;  ///< hybrid governor: see sim::MissionResult
  long learned_rejected = 0;
  long learned_unchanged = 0;
  long extrapolated_verified = 0;  ///< recorded only when the scenario extrapolates
  long extrapolated_rejected = 0;
  long learned_held = 0;
  int post_capture_violations = 0;  ///< fault plant only; absent from records when 0
  int maintenance_updates = 0;      ///< see sim::MissionResult
  long extension_steps = 0;
  int unverified_updates = 0;      ///< updates flagged "no verified shift" (SPEC §5)
  int budget_limited_updates = 0;  ///< updates whose prediction budget ran out
  long update_steps_max = 0;       ///< steps of the largest active update
  std::string trajectory_sha256;   ///< of the trajectory CSV: bit-for-bit identity of the run
  // Wall-clock measurements: not reproducible, excluded from every identity check.
  double update_time_sum_s = 0.0;
  double update_time_mean_s = 0.0;
  double update_time_max_s = 0.0;
  double inference_time_sum_s = 0.0;     ///< hybrid: in the predictor
  double verification_time_sum_s = 0.0;  ///< hybrid: verifying predicted shifts
  double bisection_time_sum_s = 0.0;     ///< in bisections (every update of "tsg")
};

struct CampaignProgress {
  int done = 0;     ///< records present (resumed ones included)
  int total = 0;    ///< records this process is responsible for
  int resumed = 0;  ///< records found at start
  double elapsed_s = 0.0;
};

struct CampaignResult {
  bool complete = false;  ///< every record of this shard exists; aggregates written
  bool interrupted = false;
  int done = 0;
  int total = 0;
  std::string out_dir;
};

/// Flies run `run_index` of `seed` with one governor; fills *trajectory_csv when non-null.
/// Throws InputError when no feasible dispersed start exists within dispersion.max_draws.
/// "ltsg" needs `predictor_model` (ReadModel).
RunRecord FlyCase(const Scenario& scenario,
                  const governor::ClosedLoopModel& model,
                  const governor::TerminalCertificate* certificate,
                  const std::string& governor,
                  std::uint64_t seed,
                  std::uint64_t run_index,
                  std::string* trajectory_csv,
                  const learn::PredictorModel* predictor_model = nullptr);

/// Runs (or, with resume, continues) a campaign. Calls `progress` after every record (from
/// worker threads, serialized). Stops scheduling new runs when *cancel becomes true; records
/// already written stay valid. Throws InputError for an incompatible existing directory.
CampaignResult RunCampaign(const Scenario& scenario,
                           const CampaignOptions& options,
                           const std::function<void(const CampaignProgress&)>& progress = {},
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

/// Parses "I/M" (0 <= I < M). Throws InputError naming the flag otherwise.
void ParseShard(const std::string& text, int* index, int* count);

/// Reads a record file. Throws InputError naming the file and the field on a bad record.
RunRecord ReadRunRecord(const std::string& path);
/// Same from text; `source` names it in error messages.
RunRecord ParseRunRecord(const std::string& text, const std::string& source);

/// Returns the deterministic fields of a record as canonical JSON text (for identity checks).
std::string DeterministicJson(const RunRecord& record);

}  // namespace ltsg::io
