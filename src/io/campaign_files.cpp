// SPDX-License-Identifier: MIT
#include "ltsg/io/campaign_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <limits>
#include <string_view>

#include "io/outcome_io.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/results_file.hpp"

namespace ltsg::io {
namespace fs = std::filesystem;

// Writes results.h5, runs.csv, failures.csv and summary.json (last).
void WriteCampaignAggregates(const std::filesystem::path& dir,
                             const config::Scenario& sc,
                             const record::CampaignSummary& summary,
                             const std::vector<record::RunRecord>& records,
                             const std::string& retain,
                             const TrajectorySource& trajectories) {
  // runs.csv: the run's identity, its outcome (sim::OutcomeFields()), its trajectory hash and
  // timings; the messages go to failures.csv.
  const internal::OutcomeSelection deterministic{sim::kInRunsCsv, false};
  const internal::OutcomeSelection wall_clock{sim::kInRunsCsv, true};
  std::string csv =
      "run_index,seed,governor,draws,rel_x_km,rel_y_km,rel_z_km,rel_vx_km_s,rel_vy_km_s,"
      "rel_vz_km_s";
  internal::AppendOutcomeCsvHeader(csv, deterministic);
  csv += ",trajectory_sha256";
  internal::AppendOutcomeCsvHeader(csv, wall_clock);
  csv += "\n";
  std::string failures = "run_index,governor,status,message\n";
  for (const auto& r : records) {
    csv += fmt::format("{},{},{},{}", r.run_index, r.seed, r.governor, r.draws);
    for (int i = 0; i < 6; ++i) csv += fmt::format(",{}", r.relative_eci[i]);
    internal::AppendOutcomeCsv(csv, r, deterministic);
    csv += "," + r.trajectory_sha256;
    internal::AppendOutcomeCsv(csv, r, wall_clock);
    csv += "\n";
    if (!r.success) {
      std::string msg = r.message;
      std::replace(msg.begin(), msg.end(), '"', '\'');
      failures +=
          fmt::format("{},{},{},\"{}\"\n", r.run_index, r.governor, sim::ToString(r.status), msg);
    }
  }
  ResultsInfo info;
  info.kind = "campaign";
  info.scenario = sc.name;
  info.scenario_hash = sc.hash;
  info.seed = summary.seed;
  info.runs = static_cast<int>(summary.runs);
  for (const record::GovernorSummary& g : summary.governors) info.governors.push_back(g.governor);
  info.mu_km3_s2 = sc.closed_loop.mu_km3_s2;
  info.epoch = sc.epoch;
  info.results_sha256 = summary.results_sha256;
  info.retain = retain;
  {
    ResultsWriter h5(dir / "results.h5", info);
    for (const auto& r : records) {
      const std::optional<record::TrajectoryTable> t =
          trajectories ? trajectories(r) : std::optional<record::TrajectoryTable>();
      h5.Add(r, t ? &*t : nullptr);
    }
    h5.Commit();
  }
  WriteFileAtomic((dir / "runs.csv").string(), csv);
  WriteFileAtomic((dir / "failures.csv").string(), failures);
  WriteFileAtomic((dir / "summary.json").string(), CampaignSummaryJson(summary));
}

void RemoveStaleTemporaries(const std::filesystem::path& dir) {
  if (!fs::exists(dir)) return;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.size() > 1 && name[0] == '.' &&
        name.find(".tmp.") != std::string::npos)
      fs::remove(e.path());
  }
}

}  // namespace ltsg::io
