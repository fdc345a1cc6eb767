// SPDX-License-Identifier: MIT
// Output files of a mission (README "Outputs"): summary.json, trajectory.csv, manifest.json,
// config.resolved.toml, gains.csv. Every file is written atomically (temporary file + rename).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/io/scenario_config.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::io {

/// Writes `content` to `path` through a temporary file in the same directory, flushed and
/// renamed over the target, so readers never see a partial file. Throws IoError on failure.
void WriteFileAtomic(const std::string& path, std::string_view content);

/// Identity of one mission for its summary.
struct MissionLabel {
  std::string governor;  ///< "tsg", "none", ...
  std::uint64_t seed = 0;
  std::optional<std::uint64_t> run_index;  ///< dispersed draw, or nominal when empty
  int draws = 1;                           ///< dispersion draws made for this run (1 when nominal)
};

/// Returns summary.json: the keys the README lists, then the initial shift and the work done.
std::string MissionSummaryJson(const Scenario& scenario,
                               const MissionLabel& label,
                               const sim::MissionResult& result);

/// The counters of a summary.json: of a mission (`governor` empty) or of one governor of a
/// campaign. Counters the file lacks (an older ltsg) read as 0. Throws InputError naming the file
/// and the key.
sim::MissionCounters ReadSummaryCounters(const std::string& path, const std::string& governor = "");

/// Returns trajectory.csv: one row per control step, units in the header, ECI.
std::string TrajectoryCsv(const sim::MissionResult& result);
struct TrajectoryTable;
/// The same from a table (results_file.hpp) of the same values.
std::string TrajectoryCsv(const TrajectoryTable& table);

/// Returns manifest.json: program version, git commit, compiler, build type, scenario hash, seed
/// and the command line.
std::string ManifestJson(const Scenario& scenario, std::uint64_t seed, const std::string& command);

/// How gains.csv begins: `ltsg gains` replaces only a file that begins so.
inline constexpr std::string_view kGainsCsvHeaderStart = "phase_s,K00,";

/// Returns gains.csv: phase_s then the 18 entries of K row by row, one row per table node.
std::string GainsCsv(const governor::ClosedLoopModel& model);

}  // namespace ltsg::io
