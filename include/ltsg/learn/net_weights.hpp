// SPDX-License-Identifier: MIT
// The parameters of a predictor network (the paper's §IV LSTM, or the ablation's MLP), in
// LibTorch's layout: what a model file holds and EigenNet runs.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>

namespace ltsg::learn {

enum class Architecture : std::uint8_t {
  kLstm,  ///< the paper's sequence model
  kMlp,   ///< feed-forward over the flattened window (w = 1: the current state only)
};
const char* ToString(Architecture a);  ///< "lstm", "mlp"
bool ParseArchitecture(std::string_view name, Architecture* out);

/// Every parameter of one network, in LibTorch's layout (LSTM gate order i, f, g, o).
struct NetWeights {
  Architecture architecture = Architecture::kLstm;
  int features = 0;  ///< F
  int hidden = 0;    ///< h
  int window = 0;    ///< w: the MLP's input is w F values; the LSTM takes any length (0)
  double bn_eps = 1e-5;
  Eigen::VectorXd bn_weight, bn_bias, bn_running_mean, bn_running_var;  ///< dim F
  Eigen::MatrixXd weight_ih;                                            ///< LSTM: 4h x F
  Eigen::MatrixXd weight_hh;                                            ///< LSTM: 4h x h
  Eigen::VectorXd bias_ih, bias_hh;                                     ///< LSTM: 4h
  Eigen::MatrixXd l1_weight;                                            ///< MLP: h x wF
  Eigen::VectorXd l1_bias;                                              ///< MLP: h
  Eigen::MatrixXd l2_weight;                                            ///< MLP: h x h
  Eigen::VectorXd l2_bias;                                              ///< MLP: h
  Eigen::MatrixXd fc_weight;                                            ///< 1 x h
  double fc_bias = 0.0;
  /// Returns "" when every shape matches (architecture, features, hidden, window) and every
  /// value is finite and running_var > 0; otherwise a message naming the parameter,
  /// "expected N, got M".
  std::string Check() const;
};

}  // namespace ltsg::learn
