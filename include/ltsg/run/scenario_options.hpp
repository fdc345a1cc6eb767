// SPDX-License-Identifier: MIT
// The run-time options a scenario implies (README "Scenario file format"): the governors'
// model under [faults], a run's mission options and the L-TSG's options. io reads the file;
// these build what flies from it.
#pragma once

#include <cstdint>
#include <string>

#include "ltsg/config/scenario.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/governor/hybrid_governor.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::run {

/// The governors' model: the scenario's model under the tightened constraints of [faults] (the
/// same model when no tightening is set).
governor::ClosedLoopModel GovernorModelOf(const config::Scenario& s,
                                          const governor::ClosedLoopModel& nominal);

/// The mission options of a run: the scenario's, the faults' random stream set for the run and
/// the executed trajectory judged with the scenario's (untightened) constraints.
sim::MissionOptions MissionOptionsOf(const config::Scenario& s,
                                     std::uint64_t seed,
                                     std::uint64_t run_index);

/// The L-TSG options of a scenario: its [learning] parameters with its current TSG options
/// (so that a TSG option changed after loading reaches the hybrid governor's fallback too).
governor::HybridOptions HybridOptionsOf(const config::Scenario& s);

/// The directory --governor ltsg uses for `scenario` without --models: learning.models_dir,
/// or models/<scenario.name> beside the scenario file's directory; relative paths are taken
/// from the scenario file's directory.
std::string DefaultModelDir(const config::Scenario& scenario);

}  // namespace ltsg::run
