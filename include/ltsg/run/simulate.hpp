// SPDX-License-Identifier: MIT
// One mission from a scenario (`ltsg simulate`, the Python module's simulate): the nominal or a
// dispersed start, flown by one or more governors from the same initial state.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ltsg/common/types.hpp"
#include "ltsg/config/scenario.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/learn/predictor_model.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::run {

struct SimulateOptions {
  std::vector<std::string> governors = {"tsg"};  ///< each flown from the same start, in order
  std::uint64_t seed = 1;                        ///< dispersion master seed
  std::optional<std::uint64_t> run_index;        ///< dispersed draw K of `seed`; unset: nominal
  bool record_trajectory = true;
};

struct FlownMission {
  record::MissionLabel label;  ///< governor, seed, run index and draws, as summary.json has them
  sim::MissionResult result;
};

/// Flies each governor of `options` from the scenario's nominal start (or dispersed draw
/// run_index). `predictor_model` is required when a governor is "ltsg" (PredictorModelFor).
/// Throws InputError naming the scenario file and key when the start is infeasible (the nominal
/// state violates a constraint, no feasible draw within dispersion.max_draws, or no feasible
/// initial shift) and for an unknown or repeated governor name. A mission that fails in flight
/// is a result, not an error (MissionResult::status).
std::vector<FlownMission> Simulate(const config::Scenario& scenario,
                                   const ScenarioModel& model,
                                   const SimulateOptions& options,
                                   const learn::PredictorModel* predictor_model = nullptr);

/// The Deputy's ECI state at step 0 that Simulate flies, and the dispersion draws it took (1
/// when nominal). Throws InputError naming the scenario file and key when the nominal state
/// violates a constraint or no feasible draw exists within dispersion.max_draws.
struct DeputyStart {
  State deputy_eci;
  int draws = 1;
};
DeputyStart StartOf(const config::Scenario& scenario,
                    const governor::ClosedLoopModel& model,
                    std::uint64_t seed,
                    std::optional<std::uint64_t> run_index);

/// True when `dir` may be replaced by a new simulate output: absent, empty, or written by
/// `ltsg simulate` itself (one governor, or a comparison with one subdirectory per governor, and
/// the report of either). Anything else (a campaign, a user's files) is refused.
bool IsSimulateOutput(const std::filesystem::path& dir);

/// Writes the outputs of `flown` into `dir` (README "Outputs"): summary.json, trajectory.csv,
/// config.resolved.toml and manifest.json, in `dir` for one governor or in dir/<governor>/ for
/// several, and one results.h5; staged and replacing `dir` as a whole (io::StagingDir).
/// `command` is the command line the manifest records.
void WriteSimulateOutputs(const std::string& dir,
                          const config::Scenario& scenario,
                          std::uint64_t seed,
                          const std::string& command,
                          const std::vector<FlownMission>& flown);

/// Throws InputError("--governor", name) for an unknown or repeated name, or an empty list.
void CheckGovernorList(const std::vector<std::string>& governors);

/// Parses a governor list as --governor gives it ("ltsg,tsg"): names checked, none repeated.
std::vector<std::string> ParseGovernorList(const std::string& list);

}  // namespace ltsg::run
