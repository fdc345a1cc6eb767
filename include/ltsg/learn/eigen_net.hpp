// SPDX-License-Identifier: MIT
// The predictor networks: the paper's (§IV) BatchNorm1d over the input features of every window
// sample -> one-layer LSTM (hidden h) -> dropout -> linear -> sigmoid, and, for the ablation, a
// feed-forward network over the same normalized window (flattened) -> two ReLU layers of width h
// -> dropout -> linear -> sigmoid. EigenNet runs either without allocating (no LibTorch at run
// time, SPEC §8).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "ltsg/learn/instruction_set.hpp"
#include "ltsg/learn/net_weights.hpp"

namespace ltsg::learn {

/// Arithmetic of the LSTM recurrence at inference (docs/performance.md, "Inference"): double
/// matches LibTorch to 1e-12; single halves the bytes streamed and doubles the vector width, at
/// ~1e-6 of the output (the network still trains and stores in double).
enum class Precision : std::uint8_t { kDouble, kSingle };
const char* ToString(Precision p);  ///< "double", "single"
bool ParsePrecision(std::string_view name, Precision* out);

struct InferenceOptions {
  Precision precision = Precision::kDouble;
  /// Kernels to run (a set the CPU lacks falls back to the widest it has); default: the best.
  InstructionSet isa = BestInstructionSet();
};

/// Inference with preallocated buffers: Forward never allocates. Not thread-safe (one per
/// governor); copies the weights. The LSTM runs vectorized kernels in the options' precision and
/// instruction set (AVX-512, AVX2 + FMA, or the portable x86-64 baseline).
class EigenNet {
 public:
  explicit EigenNet(const NetWeights& w, const InferenceOptions& options = {});
  ~EigenNet();
  EigenNet(EigenNet&&) noexcept;
  EigenNet& operator=(EigenNet&&) noexcept;
  /// Returns the sigmoid output in (0, 1) for a window of `steps` samples, oldest first,
  /// `x` row-major (steps x F). An MLP needs steps == window (NaN otherwise).
  double Forward(const double* x, int steps);
  int features() const { return w_.features; }
  int hidden() const { return w_.hidden; }
  Precision precision() const { return options_.precision; }
  /// The instruction set the LSTM kernels run.
  InstructionSet isa() const { return options_.isa; }

 private:
  struct Kernels;
  double ForwardLstm(const double* x, int steps);
  double ForwardMlp(const double* x, int steps);
  NetWeights w_;
  InferenceOptions options_;
  Eigen::VectorXd bn_scale_, bn_shift_;  // folded BatchNorm
  Eigen::VectorXd xn_, h_, c_;           // MLP: xn_ wF; h_, c_: h
  std::unique_ptr<Kernels> kernels_;     // LSTM: the prepared weights of the chosen precision
};

}  // namespace ltsg::learn
