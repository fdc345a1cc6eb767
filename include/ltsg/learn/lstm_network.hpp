// SPDX-License-Identifier: MIT
// The predictor networks: the paper's (§IV) BatchNorm1d over the input features of every window
// sample -> one-layer LSTM (hidden h) -> dropout -> linear -> sigmoid, and, for the ablation, a
// feed-forward network over the same normalized window (flattened) -> two ReLU layers of width h
// -> dropout -> linear -> sigmoid. EigenNet runs either without allocating (no LibTorch at run
// time, SPEC §8).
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

/// Inference with preallocated buffers: Forward never allocates. Not thread-safe (one per
/// governor); copies the weights.
class EigenNet {
 public:
  explicit EigenNet(const NetWeights& w);
  /// Returns the sigmoid output in (0, 1) for a window of `steps` samples, oldest first,
  /// `x` row-major (steps x F). An MLP needs steps == window (NaN otherwise).
  double Forward(const double* x, int steps);
  int features() const { return w_.features; }
  int hidden() const { return w_.hidden; }

 private:
  double ForwardLstm(const double* x, int steps);
  double ForwardMlp(const double* x, int steps);
  NetWeights w_;
  Eigen::VectorXd bn_scale_, bn_shift_, bias_;  // folded BatchNorm; b_ih + b_hh
  Eigen::VectorXd xn_, gates_, h_, c_;          // xn_: F (LSTM) or wF (MLP); h_, c_: h
};

}  // namespace ltsg::learn
