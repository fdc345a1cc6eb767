// SPDX-License-Identifier: MIT
// ltsg inspect: validate a dataset or a results.h5 (HDF5), or a run record, and print what it
// holds.
#include <fmt/core.h>

#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/dataset.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/io/results_file.hpp"
#include "ltsg/run/campaign.hpp"

namespace ltsg::apps {

Runner AddInspectCommand(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  app.add_option("path", *path, "Dataset or results file (.h5), or run record (.json)")->required();
  return [path]() {
    if (std::filesystem::path(*path).extension() == ".json") {
      const record::RunRecord r = io::ReadRunRecord(*path);
      fmt::print("{}: run {} ({}), {}, violations {}, delta-V {:.6f} km/s\n", *path, r.run_index,
                 r.governor, sim::ToString(r.status), r.violations, r.delta_v_km_s);
      // A kept CSV trajectory beside it (--format csv) must be this record's.
      std::filesystem::path csv(*path);
      csv.replace_extension(".trajectory.csv");
      if (std::filesystem::exists(csv)) {
        io::CheckedTrajectory(io::ReadTrajectoryCsv(csv.string()), r, csv.string());
        fmt::print("  {}: its SHA-256 matches the record\n", csv.string());
      }
      return 0;
    }
    if (io::IsResultsFile(*path)) {
      fmt::print("{}", io::ResultsFile(*path).Validate());
      return 0;
    }
    const io::Dataset d = io::ReadDataset(*path);
    std::size_t per_split[3] = {0, 0, 0};
    for (auto s : d.split) ++per_split[s];
    fmt::print("{}: schema {}, scenario {} ({}), seed {}, P_TSG {} s\n", *path, d.schema_version,
               d.scenario_name, d.scenario_hash.substr(0, 16), d.seed, d.p_tsg_s);
    fmt::print("  {} trajectories ({} train, {} validation, {} test), {} samples, content {}\n",
               d.trajectories(), per_split[0], per_split[1], per_split[2], d.samples(),
               d.content_sha256.substr(0, 16));
    if (d.relabel)
      fmt::print("  relabelled: flown by {} (model.json {}), {}, round {}\n", d.relabel->model_name,
                 d.relabel->model_sha256.substr(0, 16), d.relabel->rule, d.relabel->round);
    return 0;
  };
}

}  // namespace ltsg::apps
