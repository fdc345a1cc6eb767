// SPDX-License-Identifier: MIT
// The predictor network of the paper (§IV): BatchNorm1d over the input features of every window
// sample -> one-layer LSTM (hidden h) -> dropout -> linear -> sigmoid, and an allocation-free
// Eigen implementation of its inference (no LibTorch at run time, SPEC §8).
#pragma once

#include <Eigen/Core>
#include <string>

namespace ltsg::learn {

/// Every parameter of one network, in LibTorch's layout and gate order (i, f, g, o).
struct LstmWeights {
  int features = 0;  ///< F
  int hidden = 0;    ///< h
  double bn_eps = 1e-5;
  Eigen::VectorXd bn_weight, bn_bias, bn_running_mean, bn_running_var;  ///< dim F
  Eigen::MatrixXd weight_ih;                                            ///< dim 4h x F
  Eigen::MatrixXd weight_hh;                                            ///< dim 4h x h
  Eigen::VectorXd bias_ih, bias_hh;                                     ///< dim 4h
  Eigen::MatrixXd fc_weight;                                            ///< dim 1 x h
  double fc_bias = 0.0;
  /// Returns "" when every shape matches (features, hidden) and every value is finite and
  /// running_var > 0; otherwise a message naming the parameter, "expected N, got M".
  std::string Check() const;
};

/// Inference with preallocated buffers: Forward never allocates. Not thread-safe (one per
/// governor); copies the weights.
class EigenLstm {
 public:
  explicit EigenLstm(const LstmWeights& w);
  /// Returns the sigmoid output in (0, 1) for a window of `steps` samples, oldest first,
  /// `x` row-major (steps x F).
  double Forward(const double* x, int steps);
  int features() const { return w_.features; }
  int hidden() const { return w_.hidden; }

 private:
  LstmWeights w_;
  Eigen::VectorXd bn_scale_, bn_shift_, bias_;  // folded BatchNorm; b_ih + b_hh
  Eigen::VectorXd xn_, gates_, h_, c_;
};

}  // namespace ltsg::learn
