// SPDX-License-Identifier: MIT
// Run records (README "Outputs", docs/campaigns.md): the identity and outcome of one (run,
// governor), as runs/<gov>/run_<K>.json, a row of runs.csv and of results.h5 /runs. The outcome's
// fields are sim::OutcomeFields(); this file adds the run's identity around them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ltsg/common/statistics.hpp"
#include "ltsg/common/types.hpp"
#include "ltsg/sim/mission_outcome.hpp"

namespace ltsg::io {

/// Identity of one mission for its summary and record.
struct MissionLabel {
  std::string governor;  ///< "tsg", "none", ...
  std::uint64_t seed = 0;
  std::optional<std::uint64_t> run_index;  ///< dispersed draw, or nominal when empty
  int draws = 1;                           ///< dispersion draws made for this run (1 when nominal)
};

/// One (run, governor) of a campaign, or the mission of a simulate: its identity, its outcome
/// (sim::MissionOutcome, written and read through sim::OutcomeFields()) and its trajectory hash.
struct RunRecord : sim::MissionOutcome {
  std::uint64_t run_index = 0;
  std::uint64_t seed = 0;
  std::string governor;
  std::string scenario_hash;  ///< of the scenario flown: resume checks it against the manifest
  int draws = 0;
  int rejected = 0;
  State relative_eci = State::Zero();  ///< dispersed X_d(t0) - X_c(t0)
  State deputy_eci = State::Zero();    ///< X_d(t0) flown
  std::string trajectory_sha256;       ///< of the trajectory's values (TrajectorySha256): identity
  LogHistogram update_time_histogram;  ///< every active update's time (percentiles; wall clock)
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

}  // namespace ltsg::io
