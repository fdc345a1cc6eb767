// SPDX-License-Identifier: MIT
// A trained time-shift predictor as models/NAME/ holds it (model.json + one weights file per
// phase model, docs/learning.md): architecture, features, windows, normalization, provenance.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ltsg/learn/eigen_net.hpp"
#include "ltsg/learn/features.hpp"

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
  double test_mse_s2 = 0.0;                                         ///< in seconds squared
  double test_mae_s = 0.0;
  double test_unsafe_share = 0.0;    ///< predictions closer to 0 than the label
  long verified_windows = 0;         ///< test windows checked with the closed loop
  double test_verified_share = 0.0;  ///< of those, the predicted shift (clipped) verified
};

/// What the network's output encodes (min-max normalized to [0, 1] over the training split).
enum class LabelKind : std::uint8_t {
  kTBack,      ///< t_back itself (the paper)
  kIncrement,  ///< t_back - t_back_prev >= 0: the step the bisection took from the shift in force
};
const char* ToString(LabelKind k);  ///< "t_back_s", "increment_s" (model.json)
bool ParseLabelKind(std::string_view name, LabelKind* out);

/// One phase model.
struct PhaseModel {
  PhaseSpec spec;
  HyperParams hyper;
  LabelKind label = LabelKind::kTBack;
  double label_min_s = 0.0;  ///< min-max normalization of the label over the training split
  double label_max_s = 0.0;
  std::string weights_file;  ///< file name inside the model directory
  NetWeights weights;
  PhaseMetrics metrics;
  /// The label of a sample in units of `unit_s` (LabelUnit: 1 s, or the Chief period of an
  /// orbit-scaled model; then label_min_s and label_max_s are in periods).
  double Target(double t_back_s, double t_back_prev_s, double unit_s = 1.0) const {
    return (label == LabelKind::kIncrement ? t_back_s - t_back_prev_s : t_back_s) / unit_s;
  }
  /// The shift the network output y in [0, 1] stands for, s.
  double Shift(double y, double t_back_prev_s, double unit_s = 1.0) const {
    const double v = Denormalize(y) * unit_s;
    return label == LabelKind::kIncrement ? t_back_prev_s + v : v;
  }
  double Denormalize(double y) const { return label_min_s + y * (label_max_s - label_min_s); }
  double Normalize(double label_s) const {
    return (label_s - label_min_s) / (label_max_s - label_min_s);
  }
};

/// A closed interval of one orbital element (angles in rad).
struct ElementRange {
  double lo = 0.0, hi = 0.0;
};

/// The orbits one model flies (docs/learning.md, "One model for a family of orbits"): what a
/// family file declares (config/family.hpp), recorded in model.json and checked against a
/// scenario's Chief (config::WhyOutside).
struct OrbitFamily {
  std::string name;
  std::string hash;       ///< SHA-256 of the family's canonical text (config::Family)
  std::string loop_hash;  ///< the base scenario's config::Scenario::loop_hash
  double mu_km3_s2 = 0.0;
  double body_radius_km = 0.0;
  ElementRange perigee_altitude_km, eccentricity, inclination_rad, raan_rad, argp_rad, nu0_rad;
};

struct PredictorModel {
  int schema_version = kModelSchemaVersion;
  std::string name;
  std::string scenario_name;
  std::string scenario_hash;  ///< hash of the scenario the dataset was flown with
  std::string dataset_sha256;
  std::uint64_t seed = 0;
  std::string libtorch_version;
  /// What `ltsg train` trained it from (dataset, configuration, hyperparameters): a later
  /// training into the same directory compares it to decide between resuming and replacing.
  /// "" in models written before it was recorded.
  std::string training_setup;
  FeatureSet features = FeatureSet::kPhysics;
  double period_s = 0.0;  ///< the Chief period; 0 in a family model (each orbit its own)
  /// Family models only (features kOrbit): the orbits it flies. Then scenario_hash is the
  /// family's hash, and a scenario is checked by its loop_hash and Chief elements.
  std::optional<OrbitFamily> family;
  double near_distance_km = 1.0;
  std::vector<PhaseModel> phases;
  PhaseLayout Layout() const;
  int max_window() const;
};

}  // namespace ltsg::learn
