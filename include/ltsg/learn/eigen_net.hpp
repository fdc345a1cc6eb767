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

namespace ltsg::learn {

enum class Architecture : std::uint8_t {
  kLstm,  ///< the paper's sequence model
  kMlp,   ///< feed-forward over the flattened window (w = 1: the current state only)
};
const char* ToString(Architecture a);  ///< "lstm", "mlp"
bool ParseArchitecture(std::string_view name, Architecture* out);

/// Arithmetic of the LSTM recurrence at inference (docs/performance.md, "Inference"): double
/// matches LibTorch to 1e-12; single halves the bytes streamed and doubles the vector width, at
/// ~1e-6 of the output (the network still trains and stores in double).
enum class Precision : std::uint8_t { kDouble, kSingle };
const char* ToString(Precision p);  ///< "double", "single"
bool ParsePrecision(std::string_view name, Precision* out);

/// The instruction sets the LSTM kernels are compiled for (x86-64; elsewhere only kPortable).
enum class InstructionSet : std::uint8_t { kPortable, kAvx2, kAvx512 };
const char* ToString(InstructionSet isa);  ///< "portable", "avx2", "avx512"
/// Returns true when this CPU and build run `isa`'s kernels.
bool Supports(InstructionSet isa);
/// The widest supported set, or LTSG_ISA=portable|avx2|avx512 when set (and supported): pin it to
/// have bit-identical inference across CPU families (fused multiply-adds differ between sets).
InstructionSet BestInstructionSet();

struct InferenceOptions {
  Precision precision = Precision::kDouble;
  /// Kernels to run (a set the CPU lacks falls back to the widest it has); default: the best.
  InstructionSet isa = BestInstructionSet();
};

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
