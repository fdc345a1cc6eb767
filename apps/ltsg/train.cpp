// SPDX-License-Identifier: MIT
// ltsg train: the phase models of the time-shift predictor from a dataset (docs/learning.md):
// optional grid search with k-fold cross-validation (sharded like campaigns), then the final
// training of each phase with early stopping, test metrics and closed-loop verification rates.
#include <fmt/core.h>

#include <csignal>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/run/train_predictor.hpp"
#include "ltsg/run/worker_pool.hpp"
#include "mpi_session.hpp"

namespace ltsg::apps {
namespace {

struct Args {
  std::vector<std::string> data;
  std::string scenario, out, config, grid, shard = "0/1";
  int folds = 0, jobs = 1, train_stride = 0;
  double budget_minutes = 0.0;
  bool resume = false, quiet = false, mpi = false, force = false;
  std::vector<std::string> sets;
};

}  // namespace

Runner AddTrainCommand(CLI::App& app) {
  auto a = std::make_shared<Args>();
  app.add_option("--data", a->data,
                 "Dataset HDF5 file (ltsg dataset); repeat, or separate by commas, to train on "
                 "the union of TSG and relabelled datasets")
      ->required()
      ->expected(1)
      ->delimiter(',')
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--scenario", a->scenario, "Scenario TOML file the dataset was flown with")
      ->required();
  app.add_option("--out", a->out, "Model directory to write (models/NAME)")->required();
  app.add_option("--config", a->config, "Training configuration TOML (default: SPEC defaults)");
  app.add_option("--grid", a->grid, "Hyperparameter grid TOML: grid search with k-fold CV first");
  app.add_option("--folds", a->folds, "Folds of the cross-validation (default: config, 10)")
      ->check(IntegerIn<int>(2));
  app.add_option("--train-stride", a->train_stride,
                 "Every N-th training window per epoch, rotating (default: config's "
                 "training.train_stride)")
      ->check(IntegerIn<int>(1));
  app.add_option("--budget-minutes", a->budget_minutes,
                 "Wall time of the final training: each phase model stops after the epoch that "
                 "would pass its share, keeping its best epoch (0: no limit)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  app.add_option("--jobs", a->jobs, "Parallel trainings (each single-threaded)")
      ->check(IntegerIn<int>(1))
      ->capture_default_str();
  CLI::Option* shard_option =
      app.add_option("--shard", a->shard, "Grid search: run configurations with index mod M = I")
          ->capture_default_str();
  app.add_flag("--resume", a->resume,
               "Continue from the checkpoints and grid records; a finished model of this same "
               "training is kept as it is");
  app.add_flag("--force", a->force, "Replace a finished model of another training in --out");
  app.add_flag("--mpi", a->mpi,
               "Under mpirun: rank r searches grid shard r/P, rank 0 trains the final models");
  app.add_flag("--quiet", a->quiet, "No progress output");
  app.add_option("--set", a->sets, "Override a scenario key: KEY=VALUE (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return [a, shard_option]() -> int {
    const config::Scenario sc = io::LoadScenario(a->scenario, a->sets);
    run::TrainPredictorOptions o;
    o.data = a->data;
    o.out = a->out;
    o.grid = a->grid;
    o.config = a->config.empty() ? config::TrainConfig{} : io::LoadTrainConfig(a->config);
    if (a->folds != 0) o.config.folds = a->folds;  // >= 2, checked by the option
    if (a->train_stride != 0) o.config.options.train_stride = a->train_stride;
    o.jobs = a->jobs;
    o.budget_seconds = 60.0 * a->budget_minutes;
    run::ParseShard(a->shard, &o.shard_index, &o.shard_count);
    CheckNoShardWithMpi(a->mpi, shard_option->count() > 0, a->shard);
    const MpiSession mpi(a->mpi);
    if (mpi.active()) {
      o.shard_index = mpi.rank();
      o.shard_count = mpi.size();
      o.resume = true;  // ranks share the grid records
      o.train_final = mpi.rank() == 0;
      o.all_true = [&mpi](bool mine) { return mpi.AllTrue(mine); };
    }
    o.resume = o.resume || a->resume;
    o.force = a->force;
    o.lock_role = mpi.active()        ? fmt::format("rank-{}-of-{}", mpi.rank(), mpi.size())
                  : o.shard_count > 1 ? fmt::format("shard-{}-of-{}", o.shard_index, o.shard_count)
                                      : std::string();
    o.command = CommandLine();
    if (!a->quiet)
      o.progress = [](const std::string& line) {
        fmt::print("{}\n", line);
        std::fflush(stdout);
      };
    o.cancel = &g_cancel;
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    const run::TrainPredictorSummary r = run::TrainPredictor(sc, o);
    using Outcome = run::TrainPredictorSummary::Outcome;
    if (r.outcome == Outcome::kInterrupted) {
      fmt::print(stderr, "ltsg train: {}\n", r.message);
      return 130;
    }
    if (!a->quiet && !r.message.empty()) fmt::print("{}\n", r.message);
    return 0;
  };
}

}  // namespace ltsg::apps
