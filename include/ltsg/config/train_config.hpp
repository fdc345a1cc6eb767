// SPDX-License-Identifier: MIT
// Training configuration and hyperparameter grid (TOML, docs/learning.md): per-phase
// hyperparameters, epochs, features, and the grid of the search (SPEC §6).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "ltsg/learn/predictor_model.hpp"
#include "ltsg/learn/trainer.hpp"

namespace ltsg::config {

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

/// Parses a training configuration's TOML text; every key is checked, unknown keys rejected.
/// Throws InputError naming `source` and the key. Reading the file is io::LoadTrainConfig.
TrainConfig ParseTrainConfig(std::string_view text, const std::string& source);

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

/// Parses a grid file's TOML text (io::LoadHyperGrid reads the file).
HyperGrid ParseHyperGrid(std::string_view text, const std::string& source);

}  // namespace ltsg::config
