// SPDX-License-Identifier: MIT
// The trained predictor as a governor::ShiftPredictor: keeps the feature history of the mission,
// selects the phase model (PA-SW) and runs its network (LSTM or MLP, eigen_net.hpp)
// allocation-free.
#pragma once

#include <vector>

#include "ltsg/governor/shift_predictor.hpp"
#include "ltsg/learn/predictor_model.hpp"

namespace ltsg::learn {

/// Not thread-safe; one per mission. Observe and Predict never allocate.
class NetworkPredictor final : public governor::ShiftPredictor {
 public:
  /// Throws std::invalid_argument when a phase's weights fail NetWeights::Check(). `inference`
  /// sets the networks' precision and instruction set (eigen_net.hpp).
  explicit NetworkPredictor(const PredictorModel& model, const InferenceOptions& inference = {});
  void Reset() override;
  void Observe(double time_s,
               const State& chief_eci,
               const State& deputy_eci,
               double t_back_prev_s) override;
  governor::ShiftPrediction Predict() override;

 private:
  PredictorModel model_;
  PhaseLayout layout_;
  std::vector<EigenNet> nets_;
  int features_ = 0, max_window_ = 0;
  std::vector<double> history_;  // max_window_ rows, oldest first
  long observed_ = 0;
  double last_distance_km_ = 0.0;
  double last_t_back_prev_s_ = 0.0;
  double label_unit_s_ = 1.0;  // LabelUnit of the last observed Chief state, s
};

}  // namespace ltsg::learn
