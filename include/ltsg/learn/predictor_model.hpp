// SPDX-License-Identifier: MIT
// A trained time-shift predictor as models/NAME/ holds it (model.json + one weights file per
// phase model, docs/learning.md): architecture, features, windows, normalization, provenance.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ltsg/learn/features.hpp"
#include "ltsg/learn/lstm_network.hpp"

namespace ltsg::learn {

inline constexpr int kModelSchemaVersion = 1;

/// Training hyperparameters of one phase model (SPEC §6 grid).
struct HyperParams {
  int hidden = 64;              ///< LSTM hidden size h (>= 1)
  double dropout = 0.2;         ///< in [0, 1)
  int batch = 512;              ///< mini-batch size (>= 1)
  double learning_rate = 1e-3;  ///< Adam step (> 0)
  double eta = 1.0;             ///< weight of the MSReLU over-prediction penalty (>= 0)
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// Test-split metrics of one phase model (filled by training).
struct PhaseMetrics {
  int best_epoch = 0;
  int epochs_run = 0;
  long train_windows = 0, validation_windows = 0, test_windows = 0;
  double train_loss = 0.0, validation_loss = 0.0, test_loss = 0.0;  ///< custom loss, normalized
  double test_mse_s2 = 0.0;   ///< in seconds squared
  double test_mae_s = 0.0;
  double test_unsafe_share = 0.0;  ///< predictions closer to 0 than the label
  long verified_windows = 0;       ///< test windows checked with the closed loop
  double test_verified_share = 0.0;  ///< of those, the predicted shift (clipped) verified
};

/// One phase model.
struct PhaseModel {
  PhaseSpec spec;
  HyperParams hyper;
  double label_min_s = 0.0;  ///< min-max normalization of t_back over the training split
  double label_max_s = 0.0;
  std::string weights_file;  ///< file name inside the model directory
  LstmWeights weights;
  PhaseMetrics metrics;
  /// t_back from the network output y in [0, 1].
  double Denormalize(double y) const { return label_min_s + y * (label_max_s - label_min_s); }
  double Normalize(double t_back_s) const {
    return (t_back_s - label_min_s) / (label_max_s - label_min_s);
  }
};

struct PredictorModel {
  int schema_version = kModelSchemaVersion;
  std::string name;
  std::string scenario_name;
  std::string scenario_hash;  ///< hash of the scenario the dataset was flown with
  std::string dataset_sha256;
  std::uint64_t seed = 0;
  std::string libtorch_version;
  FeatureSet features = FeatureSet::kPhysics;
  double period_s = 0.0;
  double near_distance_km = 1.0;
  std::vector<PhaseModel> phases;
  PhaseLayout Layout() const;
  int max_window() const;
};

}  // namespace ltsg::learn
