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

#include "ltsg/config/scenario.hpp"
#include "ltsg/io/campaign_summary.hpp"
#include "ltsg/io/run_record.hpp"
#include "ltsg/record/trajectory_table.hpp"

namespace ltsg::io {

/// The kept trajectory of a record for results.h5, or nullopt when it goes elsewhere (CSV) or
/// is not kept.
using TrajectorySource =
    std::function<std::optional<record::TrajectoryTable>(const record::RunRecord&)>;

/// Writes results.h5, runs.csv, failures.csv and summary.json (atomically, summary.json last)
/// for `records`, sorted as run::SortRecords sorts them, and their `summary`
/// (run::SummarizeCampaign). `retain` is recorded in results.h5 as what its trajectories group
/// holds ("full" when `trajectories` gives them); `trajectories` may be empty (none kept).
void WriteCampaignAggregates(const std::filesystem::path& dir,
                             const config::Scenario& scenario,
                             const record::CampaignSummary& summary,
                             const std::vector<record::RunRecord>& records,
                             const std::string& retain = "summary",
                             const TrajectorySource& trajectories = {});

/// Removes temporaries (".<name>.tmp.<pid>") left below dir by killed writers.
void RemoveStaleTemporaries(const std::filesystem::path& dir);

}  // namespace ltsg::io
