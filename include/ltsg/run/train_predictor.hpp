// SPDX-License-Identifier: MIT
// Training the time-shift predictor from a dataset (docs/learning.md): optional grid search
// with k-fold cross-validation (sharded like campaigns), then the final training of each phase
// with early stopping, test metrics and closed-loop verification rates, written as a model
// directory. Resumable from checkpoints and grid records; the output belongs to one job.
// Links LibTorch (ltsg::train, not installed).
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "ltsg/config/family.hpp"
#include "ltsg/config/scenario.hpp"
#include "ltsg/config/train_config.hpp"

namespace ltsg::run {

struct TrainPredictorOptions {
  /// Dataset HDF5 files (ltsg dataset), trained on as one: TSG datasets and relabelled ones
  /// (DAgger). A start (seed, trajectory index) flown in several keeps one split (checked).
  std::vector<std::string> data;
  std::string out;  ///< model directory to write; checkpoints go to <out>.work/
  /// A family model (training.features = "orbit"): the family, and for each `data` entry the
  /// member scenario it was flown with (checked as the scenario is otherwise). The scenario
  /// passed to TrainPredictor is then the family's base. nullptr: a model of one scenario.
  const config::Family* family = nullptr;
  std::vector<config::Scenario> data_scenarios;
  std::string grid;  ///< hyperparameter grid TOML; empty: no grid search
  config::TrainConfig config;
  int jobs = 1;         ///< parallel trainings (each single-threaded)
  int shard_index = 0;  ///< grid search: configurations with index mod shard_count
  int shard_count = 1;
  bool resume = false;  ///< continue from checkpoints; a finished model of this training is kept
  bool force = false;   ///< replace a finished model of another training
  /// Wall-time allowance of the final training, s (0 = none): shared between the phase models
  /// by their cost and `jobs` (learn::TrainOptions::max_epoch_seconds), docs/learning.md.
  double budget_seconds = 0.0;
  /// False on the processes of a distributed grid search that leave the final training to one.
  bool train_final = true;
  /// Joins the processes of a distributed grid search: true when every one passed true.
  std::function<bool(bool)> all_true = [](bool mine) { return mine; };
  std::string lock_role;  ///< OutputLock role ("shard-I-of-M", "rank-r-of-P"; "" alone)
  std::string command;    ///< recorded in the lock
  /// One line of progress (serialized); may be empty.
  std::function<void(const std::string&)> progress;
  const std::atomic<bool>* cancel = nullptr;
};

struct TrainPredictorSummary {
  enum class Outcome {
    kTrained,         ///< the model directory was written
    kAlreadyTrained,  ///< --resume found this training's finished model: nothing done
    kGridShardDone,   ///< this shard's grid records are written; others are missing
    kLeftToOthers,    ///< nothing for this process (train_final false)
    kInterrupted,     ///< cancelled; rerun with resume
  };
  Outcome outcome = Outcome::kTrained;
  int phases = 0;
  double seconds = 0.0;  ///< wall time of this call
  std::string message;   ///< what happened, for the user
};

/// Trains the predictor of `scenario` (the scenario the dataset was flown with). Throws
/// InputError for a dataset of another scenario, bad options, an output of another training
/// (unless force) or grid records of another search.
TrainPredictorSummary TrainPredictor(const config::Scenario& scenario,
                                     const TrainPredictorOptions& options);

}  // namespace ltsg::run
