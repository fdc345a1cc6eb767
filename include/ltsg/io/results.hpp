// SPDX-License-Identifier: MIT
// Output files of a mission (README "Outputs"): summary.json, trajectory.csv, manifest.json,
// config.resolved.toml, gains.csv. Every file is written atomically (temporary file + rename).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "ltsg/config/scenario.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/io/run_record.hpp"
#include "ltsg/record/trajectory_table.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::io {

/// Returns summary.json: the keys the README lists, then the initial shift and the work done.
std::string MissionSummaryJson(const config::Scenario& scenario,
                               const record::MissionLabel& label,
                               const sim::MissionResult& result);

/// A mission's summary.json, read back: its identity, its outcome (the fields of
/// sim::OutcomeFields() it holds; the time breakdown into the *_time_sum_s fields) and how the
/// network ran. Throws InputError naming the file and the key; fields an older ltsg did not
/// write read as their defaults.
struct MissionSummary {
  std::string scenario;
  std::string scenario_hash;
  record::MissionLabel label;
  sim::MissionOutcome outcome;
  std::string inference_precision;  ///< "" when not recorded
  std::string inference_isa;
  std::string text;  ///< the file's JSON
};
MissionSummary ReadMissionSummary(const std::string& path);

/// Returns trajectory.csv: one row per control step, units in the header, ECI.
std::string TrajectoryCsv(const sim::MissionResult& result);

/// Returns decisions.csv (docs/flight.md, "Decision logs"): the initial shift and one row per
/// active update (those that did not just keep t_back = 0), the shift as %.17g, the verdict and
/// the work. The C example writes the same text from the C API, so the two are compared as text.
std::string DecisionsCsv(const sim::MissionResult& result);

/// The same from a table (results_file.hpp) of the same values.
std::string TrajectoryCsv(const record::TrajectoryTable& table);

/// Reads a trajectory.csv. Throws InputError naming the file and line on a malformed row.
record::TrajectoryTable ReadTrajectoryCsv(const std::string& path);

/// Returns manifest.json: program version, git commit, compiler, build type, scenario hash, seed
/// and the command line.
std::string ManifestJson(const config::Scenario& scenario,
                         std::uint64_t seed,
                         const std::string& command);

/// How gains.csv begins: `ltsg gains` replaces only a file that begins so.
inline constexpr std::string_view kGainsCsvHeaderStart = "phase_s,K00,";

/// Returns gains.csv: phase_s then the 18 entries of K row by row, one row per table node.
std::string GainsCsv(const governor::ClosedLoopModel& model);

}  // namespace ltsg::io
