// SPDX-License-Identifier: MIT
// ltsg dataset: TSG trajectories from dispersed starts as an HDF5 training set (docs/dataset.md),
// or L-TSG trajectories relabelled by the TSG (--relabel-with, docs/learning.md).
#include "ltsg/io/dataset.hpp"

#include <fmt/core.h>

#include <csignal>
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/run/dataset_generation.hpp"
#include "ltsg/run/output_path.hpp"
#include "mpi_session.hpp"

namespace ltsg::apps {

Runner AddDatasetCommand(CLI::App& app) {
  struct Args {
    std::string scenario, shard = "0/1", out, relabel;
    int trajectories = 500, jobs = 0, round = 1;
    std::uint64_t seed = 1;
    bool resume = false, quiet = false, keep_parts = false, mpi = false;
    std::vector<std::string> sets;
  };
  auto a = std::make_shared<Args>();
  app.add_option("scenario", a->scenario, "Scenario TOML file")->required();
  app.add_option("--trajectories", a->trajectories, "Dispersed trajectories")
      ->check(IntegerIn<int>(1))
      ->capture_default_str();
  app.add_option("--jobs", a->jobs, "Worker threads (0: all cores)")
      ->check(IntegerIn<int>(0))
      ->capture_default_str();
  app.add_option("--seed", a->seed, "Master seed (dispersion and split)")
      ->check(IntegerIn<std::uint64_t>(0))
      ->capture_default_str();
  CLI::Option* shard_option =
      app.add_option("--shard", a->shard,
                     "Generate shard I of M; the last shard to finish assembles")
          ->capture_default_str();
  app.add_option("--out", a->out, "Output HDF5 file")->required();
  app.add_option("--relabel-with", a->relabel,
                 "Fly the L-TSG of this model directory and label its states with the TSG's "
                 "shift (DAgger; same starts as a TSG dataset of the same seed)");
  app.add_option("--round", a->round, "DAgger round recorded with --relabel-with")
      ->check(IntegerIn<int>(1))
      ->capture_default_str();
  app.add_flag("--resume", a->resume, "Continue an interrupted generation");
  app.add_flag("--keep-parts", a->keep_parts, "Keep <out>.parts/ after assembling");
  app.add_flag("--quiet", a->quiet, "No progress output");
  app.add_flag("--mpi", a->mpi, "Under mpirun: rank r generates shard r/P, rank 0 assembles");
  app.add_option("--set", a->sets, "Override a scenario key: KEY=VALUE (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return [a, shard_option]() -> int {
    const config::Scenario sc = io::LoadScenario(a->scenario, a->sets);
    run::DatasetOptions o;
    o.trajectories = a->trajectories;
    o.jobs = a->jobs;
    o.seed = a->seed;
    o.out_path = run::ResolveOutput(a->out, "--out", run::OutputShape::kFile);
    o.resume = a->resume;
    o.keep_parts = a->keep_parts;
    o.command = CommandLine();
    o.relabel_models = a->relabel;
    o.round = a->round;
    run::ParseShard(a->shard, &o.shard_index, &o.shard_count);
    CheckNoShardWithMpi(a->mpi, shard_option->count() > 0, a->shard);
    const std::string& out = o.out_path;
    const auto parent = std::filesystem::path(out).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    const MpiSession mpi(a->mpi);
    const int rank = mpi.rank();
    if (mpi.active()) {
      o.shard_index = rank;
      o.shard_count = mpi.size();
      o.resume = true;  // ranks share the parts directory
    }
    const std::string what = a->relabel.empty() ? " dataset" : " relabelled dataset";
    Progress progress(a->mpi ? fmt::format("{}{} rank {}", sc.name, what, rank) : sc.name + what,
                      a->quiet);
    if (a->mpi) o.assemble = false;  // rank 0 assembles once every rank is done
    io::DatasetResult r = run::GenerateDataset(sc, o, std::ref(progress), &g_cancel);
    if (mpi.active()) {
      if (mpi.AllTrue(!r.interrupted) && rank == 0) r = io::AssembleDataset(out, a->keep_parts);
      mpi.AllTrue(true);  // the others wait for the assembly before finalizing
      if (rank != 0) return r.interrupted ? 130 : 0;
    }
    if (r.interrupted) {
      fmt::print(stderr,
                 "ltsg dataset: interrupted after {}/{} trajectories; rerun with --resume\n",
                 r.parts_done, r.parts_total);
      return 130;
    }
    if (!r.assembled) {
      fmt::print("shard {} done; {} of {} trajectories present: the last shard assembles {}\n",
                 a->shard, r.parts_present, a->trajectories, out);
      return 0;
    }
    if (r.already_complete && !a->quiet)
      fmt::print("{}: already complete with these arguments; nothing was flown\n", out);
    const io::Dataset d = io::ReadDataset(out);  // validate what was written
    std::size_t per_split[3] = {0, 0, 0};
    for (auto s : d.split) ++per_split[s];
    if (!a->quiet) {
      fmt::print("{}: {} trajectories ({} train, {} validation, {} test), {} samples, content {}\n",
                 out, d.trajectories(), per_split[0], per_split[1], per_split[2], d.samples(),
                 d.content_sha256.substr(0, 16));
      if (d.relabel)
        fmt::print("relabelled: flown by {} (model.json {}), {}, round {}\n", d.relabel->model_name,
                   d.relabel->model_sha256.substr(0, 16), d.relabel->rule, d.relabel->round);
    }
    return 0;
  };
}

}  // namespace ltsg::apps
