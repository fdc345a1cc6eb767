// SPDX-License-Identifier: MIT
// ltsg merge and ltsg rerun: the shards of a campaign into one directory, and one run of a
// campaign flown again and compared with its record bit for bit (timings excluded).
#include <fmt/core.h>

#include <memory>

#include "commands.hpp"
#include "ltsg/run/campaign.hpp"
#include "printing.hpp"

namespace ltsg::apps {

Runner AddMergeCommand(CLI::App& app) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  app.add_option("dirs", *dirs, "Shard directories of one campaign")->required();
  auto force = std::make_shared<bool>(false);
  app.add_option("--out", *out, "Merged campaign directory")->required();
  app.add_flag("--force", *force,
               "Replace what --out holds (a campaign, a shard, other files) by the merge");
  return [dirs, out, force]() {
    run::MergeCampaigns(*dirs, *out, *force, CommandLine());
    PrintCampaignSummary(*out);
    return 0;
  };
}

Runner AddRerunCommand(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto k = std::make_shared<std::uint64_t>(0);
  app.add_option("dir", *dir, "Campaign directory")->required();
  app.add_option("--case", *k, "Run index to reproduce")
      ->check(IntegerIn<std::uint64_t>(0))
      ->required();
  app.add_option("--out", *out, "Write the re-flown trajectories and records here");
  return [dir, out, k]() {
    bool identical = false;
    const auto records = run::RerunCase(*dir, *k, *out, &identical);
    for (const auto& r : records) {
      fmt::print(
          "run {} ({}): {} ({}), violations {}, delta-V {:.6f} km/s, shift at zero {}, contact {}, "
          "trajectory {}\n",
          r.run_index, r.governor, r.success ? "success" : "failure", sim::ToString(r.status),
          r.violations, r.delta_v_km_s,
          r.dock_time_s ? fmt::format("{:.1f} s", *r.dock_time_s) : "-",
          r.contact_time_s ? fmt::format("{:.1f} s", *r.contact_time_s) : "never",
          r.trajectory_sha256.substr(0, 16));
    }
    fmt::print("{}\n", identical ? "reproduced bit for bit (timings excluded)"
                                 : "DIFFERS from the stored record");
    return identical ? 0 : 1;
  };
}

}  // namespace ltsg::apps
