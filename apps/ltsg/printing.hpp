// SPDX-License-Identifier: MIT
// What the commands print: a mission's summary, governors side by side, a campaign's summary.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ltsg/config/scenario.hpp"
#include "ltsg/run/simulate.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::apps {

/// One mission: status, assurance, shift, dock, violations, work and time of its updates.
void PrintMission(const config::Scenario& scenario,
                  std::uint64_t seed,
                  std::optional<std::uint64_t> run_index,
                  const std::string& governor,
                  const sim::MissionResult& result,
                  const std::string& out_dir);

/// Side-by-side table of the governors flown from the same start.
void PrintComparison(const std::vector<run::FlownMission>& flown);

/// A campaign's summary.json (io::ReadCampaignSummary) as a table, one column per governor.
void PrintCampaignSummary(const std::string& dir);

}  // namespace ltsg::apps
