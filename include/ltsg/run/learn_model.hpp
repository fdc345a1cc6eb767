// SPDX-License-Identifier: MIT
// A user's own model in one command (`ltsg learn`, docs/learning.md "Your own model in one
// command"): a TSG dataset, one DAgger round (train, fly, relabel, retrain), an evaluation
// campaign against the TSG and a report, sized by a wall-time budget. Resumable step by step;
// the model directory and its <out>.learn/ work directory belong to one job. Links LibTorch
// (ltsg::train).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ltsg/config/family.hpp"
#include "ltsg/config/scenario.hpp"
#include "ltsg/config/train_config.hpp"
#include "ltsg/record/campaign_summary.hpp"
#include "ltsg/run/worker_pool.hpp"

namespace ltsg::run {

/// The training configuration `ltsg learn` uses without --config: configs/leo.toml, built in.
config::TrainConfig LearnDefaultConfig();

struct LearnOptions {
  std::string out;               ///< model directory (models/NAME); work files in <out>.learn/
  double budget_minutes = 15.0;  ///< wall time the whole job aims at; 0: none (fixed sizes)
  int trajectories = 0;          ///< TSG dataset trajectories; 0: sized by the budget
  int max_epochs = 0;            ///< 0: the configuration's training.max_epochs
  int eval_runs = 100;           ///< evaluation campaign runs (TSG and L-TSG); 0: none
  /// A family (LearnFamily): the orbits the evaluation flies (eval_runs spread over them) and
  /// the trajectories of each training orbit (the dataset has trajectories / this orbits).
  int eval_orbits = 20;
  int trajectories_per_orbit = 10;
  std::uint64_t seed = 1;       ///< dataset starts and training
  std::uint64_t eval_seed = 2;  ///< evaluation starts: another seed than the training starts
  int jobs = 1;
  config::TrainConfig config = LearnDefaultConfig();
  bool resume = false;  ///< continue the job recorded in <out>.learn/plan.json
  bool force = false;   ///< start over, replacing <out> and <out>.learn/
  std::string command;  ///< recorded in the plan and the locks
  /// One line of progress (serialized); may be empty.
  std::function<void(const std::string&)> say;
  /// Progress of a flight step ("dataset", "relabel", "evaluate"); may be empty.
  std::function<void(const std::string& step, const Progress&)> progress;
  const std::atomic<bool>* cancel = nullptr;
};

struct LearnSummary {
  bool interrupted = false;
  std::string message;   ///< what happened, for the user
  std::string report;    ///< learn.md
  double seconds = 0.0;  ///< wall time of every run of the job so far
  std::optional<record::CampaignSummary> evaluation;
  /// A family: the evaluation campaign of each unseen orbit, in order.
  std::vector<record::CampaignSummary> orbit_evaluations;
};

/// Runs (or, with resume, continues) the job. Throws InputError for bad options, an output of
/// something else, or a plan.json of other arguments when resuming.
LearnSummary LearnModel(const config::Scenario& scenario, const LearnOptions& options);

/// The same job for a family of orbits (docs/learning.md, "One model for a family of orbits"):
/// training orbits drawn from the family by --seed (trajectories_per_orbit starts each), one
/// model with the orbit features for all of them, and an evaluation on eval_orbits orbits
/// drawn by --eval-seed, none trained on. The orbits' scenarios are written to
/// <out>.learn/orbits/. The training configuration must use features = "orbit" (`ltsg learn`
/// switches its built-in default to it).
LearnSummary LearnFamily(const config::Family& family, const LearnOptions& options);

}  // namespace ltsg::run
