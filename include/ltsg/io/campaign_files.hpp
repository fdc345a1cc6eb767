// SPDX-License-Identifier: MIT
// The files of a campaign directory (SPEC §2 and §5; README "Outputs"):
//   manifest.json          what was run (scenario hash, seed, runs, governors, shard), program
//   config.resolved.toml   the scenario as resolved (rerun reads it)
//   runs/<gov>/run_<K>.json          per-run record (kept unless --retain none)
//   runs/<gov>/run_<K>.trajectory.bin  with --retain full, until results.h5 holds it
//   runs/<gov>/run_<K>.trajectory.csv  with --retain full --format csv
//   results.h5  runs.csv  failures.csv  summary.json   written when every run is done
//   (results.h5: ltsg/io/results_file.hpp, docs/results.md)
// Flying the runs is ltsg/run/campaign.hpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ltsg/common/statistics.hpp"
#include "ltsg/common/types.hpp"
#include "ltsg/io/scenario_config.hpp"
#include "ltsg/sim/mission_counters.hpp"

namespace ltsg::io {

/// Per-run files a campaign keeps.
enum class Retain { kNone, kSummary, kFull };
const char* RetainName(Retain r);  ///< "none", "summary", "full"
std::optional<Retain> ParseRetain(const std::string& name);

/// Where kept trajectories go: into results.h5 (kH5) or one CSV per run (kCsv).
enum class TrajectoryFormat { kH5, kCsv };
const char* FormatName(TrajectoryFormat f);  ///< "h5", "csv"
std::optional<TrajectoryFormat> ParseFormat(const std::string& name);

/// The outcome of one (run, governor): what runs.csv and summary.json are made of. The counters
/// are the mission's (sim::MissionCounters), written and read through sim::CounterFields().
struct RunRecord : sim::MissionCounters {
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
  std::optional<double> max_h1, max_h2_km_s2, max_h3_km_s;
  double delta_v_km_s = 0.0;
  std::optional<double> dock_time_s;
  double t_back_initial_s = 0.0;
  double final_distance_km = 0.0;
  double final_rel_speed_km_s = 0.0;
  std::string trajectory_sha256;  ///< of the trajectory's values (TrajectorySha256): identity
  // Wall-clock measurements: not reproducible, excluded from every identity check.
  double update_time_sum_s = 0.0;
  double update_time_mean_s = 0.0;
  double update_time_max_s = 0.0;
  double inference_time_sum_s = 0.0;     ///< hybrid: in the predictor
  double verification_time_sum_s = 0.0;  ///< hybrid: verifying predicted shifts
  double bisection_time_sum_s = 0.0;     ///< in bisections (every update of "tsg")
  LogHistogram update_time_histogram;    ///< every active update's time (percentiles)
};

std::filesystem::path RecordPath(const std::filesystem::path& dir,
                                 const std::string& governor,
                                 std::uint64_t run_index);
std::filesystem::path TrajectoryPath(const std::filesystem::path& dir,
                                     const std::string& governor,
                                     std::uint64_t run_index);

/// The text of a record file (timings included), ending with `record_sha256`, the checksum of
/// the rest.
std::string RunRecordFileText(const RunRecord& record);

/// Reads a record file. Throws InputError naming the file and the field on a bad record, and on
/// a `record_sha256` that does not match (an edited record); `require_checksum` refuses a
/// record without one (written by an older ltsg), as a resumed campaign does.
RunRecord ReadRunRecord(const std::string& path, bool require_checksum = false);
/// Same from text; `source` names it in error messages.
RunRecord ParseRunRecord(const std::string& text,
                         const std::string& source,
                         bool require_checksum = false);

/// Returns the deterministic fields of a record as canonical JSON text (for identity checks).
std::string DeterministicJson(const RunRecord& record);

/// results_sha256: the SHA-256 of the deterministic JSON of every record, governor by governor
/// in `governors` order, records in their order (timings excluded: the same scenario and seed
/// give the same hash on any machine and any number of threads).
std::string ResultsSha256(const std::vector<RunRecord>& records,
                          const std::vector<std::string>& governors);

/// Every record under dir/runs/<governor>/ for the given governors.
std::vector<RunRecord> ReadAllRecords(const std::filesystem::path& dir,
                                      const std::vector<std::string>& governors);

struct TrajectoryTable;

/// The kept trajectory of a record for results.h5, or nullopt when it goes elsewhere (CSV) or
/// is not kept.
using TrajectorySource = std::function<std::optional<TrajectoryTable>(const RunRecord&)>;

/// Writes results.h5, runs.csv, failures.csv and summary.json (atomically, summary.json last)
/// for the given records. `retain` is recorded in results.h5 as what its trajectories group
/// holds ("full" when `trajectories` gives them); `trajectories` may be empty (none kept).
void WriteCampaignAggregates(const std::filesystem::path& dir,
                             const Scenario& scenario,
                             std::uint64_t seed,
                             int runs,
                             const std::vector<std::string>& governors,
                             std::vector<RunRecord> records,
                             const std::string& retain = "summary",
                             const TrajectorySource& trajectories = {});

/// Removes temporaries (".<name>.tmp.<pid>") left below dir by killed writers.
void RemoveStaleTemporaries(const std::filesystem::path& dir);

}  // namespace ltsg::io
