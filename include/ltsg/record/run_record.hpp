// SPDX-License-Identifier: MIT
// What one flight produced, as data (docs/architecture.md): a mission's identity and the record
// of one (run, governor): identity, outcome (sim::MissionOutcome) and trajectory hash. Its files
// are io's (ltsg/io/run_record.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "ltsg/common/statistics.hpp"
#include "ltsg/common/types.hpp"
#include "ltsg/sim/mission.hpp"
#include "ltsg/sim/mission_outcome.hpp"

namespace ltsg::record {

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
  LogHistogram update_time_histogram;  ///< every active update's (or plan's) time (wall clock)
};

/// The record of a flown mission: every counter, outcome and timing, and the trajectory hash.
/// relative_eci is X_d(t0) - X_c(t0) when the trajectory was recorded; `rejected` stays 0 (the
/// caller knows the dispersion).
RunRecord RecordOfMission(const std::string& scenario_hash,
                          const MissionLabel& label,
                          const sim::MissionResult& mission);

}  // namespace ltsg::record
