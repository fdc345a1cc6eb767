// SPDX-License-Identifier: MIT
#include "ltsg/learn/network_predictor.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "ltsg/common/check.hpp"

namespace ltsg::learn {

const char* ToString(LabelKind k) {
  return k == LabelKind::kIncrement ? "increment_s" : "t_back_s";
}

bool ParseLabelKind(std::string_view name, LabelKind* out) {
  if (name == "t_back_s")
    *out = LabelKind::kTBack;
  else if (name == "increment_s")
    *out = LabelKind::kIncrement;
  else
    return false;
  return true;
}

void HyperParams::Validate() const {
  auto bad = [](const std::string& f, const std::string& why) {
    ::ltsg::internal::ThrowInvalidArgument("HyperParams." + f + ": " + why);
  };
  if (hidden < 1) bad("hidden", "must be >= 1");
  if (!(dropout >= 0.0 && dropout < 1.0)) bad("dropout", "must be in [0, 1)");
  if (batch < 1) bad("batch", "must be >= 1");
  if (!(learning_rate > 0.0)) bad("learning_rate", "must be > 0");
  if (!(eta >= 0.0)) bad("eta", "must be >= 0");
}

PhaseLayout PredictorModel::Layout() const {
  PhaseLayout l;
  l.near_distance_km = near_distance_km;
  for (const PhaseModel& p : phases) l.phases.push_back(p.spec);
  return l;
}

int PredictorModel::max_window() const {
  int w = 0;
  for (const PhaseModel& p : phases) w = std::max(w, p.spec.window);
  return w;
}

NetworkPredictor::NetworkPredictor(const PredictorModel& model, const InferenceOptions& inference)
    : model_(model),
      layout_(model.Layout()),
      features_(FeatureCount(model.features)),
      max_window_(model.max_window()) {
  for (const PhaseModel& p : model_.phases) {
    if (p.weights.features != features_)
      ::ltsg::internal::ThrowInvalidArgument(
          "NetworkPredictor: phase " + std::string(ToString(p.spec.kind)) + " has " +
          std::to_string(p.weights.features) + " input features, the feature set has " +
          std::to_string(features_));
    if (p.weights.architecture == Architecture::kMlp && p.weights.window != p.spec.window)
      ::ltsg::internal::ThrowInvalidArgument(
          "NetworkPredictor: phase " + std::string(ToString(p.spec.kind)) + " is an MLP over " +
          std::to_string(p.weights.window) + " samples, its window is " +
          std::to_string(p.spec.window));
    nets_.emplace_back(p.weights, inference);
  }
  history_.assign(static_cast<std::size_t>(max_window_) * static_cast<std::size_t>(features_), 0.0);
}

void NetworkPredictor::Reset() {
  observed_ = 0;
  std::fill(history_.begin(), history_.end(), 0.0);
}

void NetworkPredictor::Observe(double time_s,
                               const State& chief_eci,
                               const State& deputy_eci,
                               double t_back_prev_s) {
  const std::size_t f = static_cast<std::size_t>(features_);
  if (max_window_ > 1)
    std::copy(history_.begin() + static_cast<std::ptrdiff_t>(f), history_.end(), history_.begin());
  const double mu = model_.family ? model_.family->mu_km3_s2 : 0.0;
  label_unit_s_ = ComputeFeatures(model_.features, time_s, chief_eci, deputy_eci, t_back_prev_s,
                                  model_.period_s, history_.data() + history_.size() - f, mu);
  last_distance_km_ = (Position(deputy_eci) - Position(chief_eci)).norm();
  last_t_back_prev_s_ = t_back_prev_s;
  ++observed_;
}

governor::ShiftPrediction NetworkPredictor::Predict() {
  governor::ShiftPrediction out;
  if (observed_ == 0) return out;
  const int phase = layout_.Select(observed_ == 1, last_distance_km_);
  if (phase < 0) return out;
  const int w = model_.phases[static_cast<std::size_t>(phase)].spec.window;
  if (observed_ < w) return out;  // the window is not full yet: the governor holds
  const double* x = history_.data() + static_cast<std::ptrdiff_t>((max_window_ - w) * features_);
  const double y = nets_[static_cast<std::size_t>(phase)].Forward(x, w);
  out.available = true;
  out.phase = phase;
  out.t_back_s =
      model_.phases[static_cast<std::size_t>(phase)].Shift(y, last_t_back_prev_s_, label_unit_s_);
  return out;
}

}  // namespace ltsg::learn
