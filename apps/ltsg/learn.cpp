// SPDX-License-Identifier: MIT
// ltsg learn: a model of the user's own scenario in one command (docs/learning.md, "Your own
// model in one command"): dataset, one DAgger round, evaluation against the TSG, report.
#include <fmt/core.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/run/learn_model.hpp"
#include "ltsg/run/scenario_options.hpp"

namespace ltsg::apps {
namespace {

struct Args {
  std::string scenario, out, config;
  double budget_minutes = 15.0;
  int trajectories = 0, max_epochs = 0, eval_runs = 100, jobs = 1;
  int eval_orbits = 20, per_orbit = 10;
  std::uint64_t seed = 1, eval_seed = 2;
  bool resume = false, force = false, quiet = false;
  std::vector<std::string> sets;
};

}  // namespace

Runner AddLearnCommand(CLI::App& app) {
  auto a = std::make_shared<Args>();
  app.add_option("scenario", a->scenario,
                 "Scenario TOML file, or a family file ([family]: one model for its orbits)")
      ->required();
  app.add_option("--out", a->out,
                 "Model directory to write (models/NAME); work files go to NAME.learn/ beside it")
      ->required();
  app.add_option("--budget-minutes", a->budget_minutes,
                 "Wall time the whole job aims at: sizes the dataset and the training "
                 "(0: no budget, give --trajectories)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  app.add_option("--trajectories", a->trajectories,
                 "TSG dataset trajectories (default: sized by the budget)")
      ->check(IntegerIn<int>(1));
  app.add_option("--max-epochs", a->max_epochs,
                 "Epochs per phase model at most (default: the configuration's)")
      ->check(IntegerIn<int>(1));
  app.add_option("--eval-runs", a->eval_runs,
                 "Runs of the evaluation campaign, TSG and L-TSG from the same starts (0: none)")
      ->check(IntegerIn<int>(0))
      ->capture_default_str();
  app.add_option("--eval-orbits", a->eval_orbits,
                 "A family: unseen orbits the evaluation flies (--eval-runs spread over them)")
      ->check(IntegerIn<int>(1))
      ->capture_default_str();
  app.add_option("--trajectories-per-orbit", a->per_orbit,
                 "A family: TSG trajectories of each training orbit")
      ->check(IntegerIn<int>(5))
      ->capture_default_str();
  app.add_option("--seed", a->seed, "Seed of the dataset's starts and of the training")
      ->check(IntegerIn<std::uint64_t>(0))
      ->capture_default_str();
  app.add_option("--eval-seed", a->eval_seed,
                 "Seed of the evaluation's starts (another than --seed: starts not trained on)")
      ->check(IntegerIn<std::uint64_t>(0))
      ->capture_default_str();
  app.add_option("--config", a->config,
                 "Training configuration TOML (default: configs/leo.toml, built in)");
  app.add_option("--jobs", a->jobs, "Worker threads (flights; trainings: at most 3)")
      ->check(IntegerIn<int>(1))
      ->capture_default_str();
  app.add_flag("--resume", a->resume, "Continue the job recorded in NAME.learn/plan.json");
  app.add_flag("--force", a->force, "Start over, replacing --out and NAME.learn/");
  app.add_flag("--quiet", a->quiet, "No progress output");
  app.add_option("--set", a->sets, "Override a scenario key: KEY=VALUE (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return [a]() -> int {
    std::optional<config::Family> family;
    std::optional<config::Scenario> sc;
    if (io::IsFamilyFile(a->scenario)) {
      if (!a->sets.empty())
        throw InputError(a->scenario, "--set",
                         "a family file's base scenario is set in its own file (family.scenario)");
      family = io::LoadFamily(a->scenario);
    } else {
      sc = io::LoadScenario(a->scenario, a->sets);
    }
    run::LearnOptions o;
    o.eval_orbits = a->eval_orbits;
    o.trajectories_per_orbit = a->per_orbit;
    o.out = a->out;
    o.budget_minutes = a->budget_minutes;
    o.trajectories = a->trajectories;
    o.max_epochs = a->max_epochs;
    o.eval_runs = a->eval_runs;
    o.seed = a->seed;
    o.eval_seed = a->eval_seed;
    o.jobs = a->jobs;
    if (!a->config.empty()) o.config = io::LoadTrainConfig(a->config);
    // A family's default: configs/leo.toml with the orbit features (docs/learning.md).
    if (family && a->config.empty()) o.config.features = learn::FeatureSet::kOrbit;
    o.resume = a->resume;
    o.force = a->force;
    o.command = CommandLine();
    auto bars = std::make_shared<std::map<std::string, Progress>>();
    if (!a->quiet) {
      o.say = [](const std::string& line) {
        fmt::print("{}\n", line);
        std::fflush(stdout);
      };
      o.progress = [bars, name = family ? family->orbits.name : sc->name](const std::string& step,
                                                                          const run::Progress& p) {
        auto it = bars->find(step);
        if (it == bars->end()) it = bars->emplace(step, Progress(name + " " + step, false)).first;
        it->second(p);
      };
    }
    o.cancel = &g_cancel;
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    const run::LearnSummary r = family ? run::LearnFamily(*family, o) : run::LearnModel(*sc, o);
    if (r.interrupted) {
      fmt::print(stderr, "ltsg learn: {}\n", r.message);
      return 130;
    }
    fmt::print("{}\n", r.message);
    if (family) {
      fmt::print(
          "  fly it on any orbit of the family: ltsg simulate SCENARIO --governor ltsg,tsg "
          "--models {} (e.g. {}.learn/orbits/eval-000.toml)\n",
          a->out, a->out);
      return 0;
    }
    // Where `simulate --governor ltsg` looks without --models (learning.models_dir, else
    // models/<scenario> beside the scenario's directory).
    std::error_code ec;
    const bool found = std::filesystem::equivalent(a->out, run::DefaultModelDir(*sc), ec);
    fmt::print("  fly it: ltsg simulate {} --governor ltsg,tsg{}\n", a->scenario,
               found ? std::string() : " --models " + a->out);
    return 0;
  };
}

}  // namespace ltsg::apps
