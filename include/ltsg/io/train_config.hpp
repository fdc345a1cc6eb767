// SPDX-License-Identifier: MIT
// Training configuration and hyperparameter grid files (TOML, docs/learning.md): per-phase
// hyperparameters, epochs, features, and the grid of the search (SPEC §6).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "ltsg/learn/predictor_model.hpp"
#include "ltsg/learn/trainer.hpp"

namespace ltsg::io {

struct TrainConfig {
  learn::FeatureSet features = learn::FeatureSet::kPhysics;
  learn::LabelKind label = learn::LabelKind::kTBack;  ///< training.label: "t_back" | "increment"
  learn::TrainOptions options;                        ///< max_epochs, patience, seed, train_stride
  int folds = 10;                                     ///< k of the cross-validation (>= 2)
  /// Hyperparameters per PhaseKind (initial, far, near). Default: SPEC §6 [D] values.
  std::array<learn::HyperParams, 3> hyper;
  /// Test windows verified by the closed loop per phase (evenly spaced; 0 = none).
  int verify_windows = 2000;
  std::string source;  ///< file it came from ("" = defaults)
};

/// Reads a training configuration; every key is checked, unknown keys rejected.
/// Throws InputError naming the file and the key.
TrainConfig LoadTrainConfig(const std::string& path);

/// A hyperparameter grid: the Cartesian product of the lists, in a fixed order.
struct HyperGrid {
  std::vector<int> hidden;
  std::vector<double> dropout;
  std::vector<int> batch;
  std::vector<double> learning_rate;
  std::vector<double> eta;
  std::size_t size() const;
  /// Configuration i in [0, size()): eta varies fastest, hidden slowest.
  learn::HyperParams At(std::size_t i) const;
  std::string source;
};

HyperGrid LoadHyperGrid(const std::string& path);

/// One configuration of a grid search, cross-validated (<out>.work/grid/<phase>-<config>.json):
/// the search it belongs to (`setup` and `window`), its hyperparameters and its losses.
struct GridRecord {
  std::string phase;  ///< "initial", "far", "near"
  int window = 0;
  std::string setup;  ///< what every record of one search shares (TrainingSetup::GridKey)
  std::size_t config = 0;
  learn::HyperParams hyper;
  int folds = 0;
  double mean_validation_loss = 0.0;
  std::vector<double> fold_validation_loss;
  std::vector<int> fold_best_epoch;
};

/// The record file's text.
std::string GridRecordJson(const GridRecord& record);

/// Reads a record and checks that it belongs to this search: the same setup and window and the
/// hyperparameters of configuration `config` of the grid; InputError naming the file and what
/// differs otherwise (`grid_path` and `work_grid_dir` are named in the advice).
GridRecord ReadGridRecord(const std::string& path,
                          const std::string& setup,
                          int window,
                          const learn::HyperParams& hyper,
                          std::size_t config,
                          const std::string& grid_path,
                          const std::string& work_grid_dir);

}  // namespace ltsg::io
