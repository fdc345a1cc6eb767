// SPDX-License-Identifier: MIT
// The LSTM recurrence of EigenNet (docs/performance.md, "Inference"): weights transposed and
// padded so that every gate row is one contiguous, 64-byte aligned stream, gates accumulated in
// register blocks, activations by a vectorizable exp, in double or single precision, compiled for
// the portable x86-64 baseline, AVX2 + FMA and AVX-512 and chosen at run time.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

#include "ltsg/learn/instruction_set.hpp"
#include "ltsg/learn/net_weights.hpp"

namespace ltsg::learn::internal {

using Isa = InstructionSet;

/// A 64-byte aligned array of n zero-initialized T (allocated once; never resized).
template <typename T>
class AlignedArray {
 public:
  AlignedArray() = default;
  explicit AlignedArray(std::size_t n) : n_(n) {
    const std::size_t bytes = ((n * sizeof(T) + 63) / 64) * 64;
    p_.reset(static_cast<T*>(std::aligned_alloc(64, bytes == 0 ? 64 : bytes)));
#if defined(__cpp_exceptions)
    if (!p_) throw std::bad_alloc();
#else
    if (!p_) std::abort();  // built without exceptions (docs/flight.md)
#endif
    for (std::size_t i = 0; i < n; ++i) p_.get()[i] = T(0);
  }
  T* data() { return p_.get(); }
  const T* data() const { return p_.get(); }
  T& operator[](std::size_t i) { return p_.get()[i]; }
  const T& operator[](std::size_t i) const { return p_.get()[i]; }
  std::size_t size() const { return n_; }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T, Free> p_;
  std::size_t n_ = 0;
};

/// The weights of one LSTM layer in the kernels' layout, and their work buffers: the gates
/// (i, f, g, o, LibTorch order) of one step are one vector of `stride` values, accumulated from
/// the rows of [W_ih^T; W_hh^T] (each row contiguous and 64-byte aligned) times [x_t; h_{t-1}].
template <typename T>
struct LstmPlan {
  static constexpr int kBlock = 256 / static_cast<int>(sizeof(T));  ///< gates per register block
  int features = 0;                                                 ///< F
  int hidden = 0;                                                   ///< h
  int stride = 0;                                                   ///< 4h rounded up to kBlock
  AlignedArray<double> bn_scale, bn_shift;                          ///< folded BatchNorm, F
  AlignedArray<T> w;      ///< (F + h) x stride: the rows of W_ih^T, then those of W_hh^T
  AlignedArray<T> bias;   ///< stride: b_ih + b_hh
  AlignedArray<T> gates;  ///< stride
  AlignedArray<T> input;  ///< F + h: [normalized x_t, h_{t-1}]
  AlignedArray<T> c;      ///< h
  /// Builds the plan from an LSTM's weights (w.Check() passed) and its folded BatchNorm
  /// (F scales and shifts).
  LstmPlan(const NetWeights& w, const double* bn_scale, const double* bn_shift);
};

/// Runs the recurrence over the raw samples x (row-major steps x F), normalized by the plan's
/// BatchNorm, from a zero state; writes the last hidden state (h values) to h_out. `isa` must be
/// supported (Supports()); EigenNet settles it at construction. Allocates
/// nothing. The sum order is fixed (one run reproduces another bit for bit); the ISAs differ in
/// fused multiply-adds, so the last bits depend on the path taken.
void LstmForward(Isa isa, LstmPlan<double>* plan, const double* x, int steps, double* h_out);
void LstmForward(Isa isa, LstmPlan<float>* plan, const double* x, int steps, double* h_out);

}  // namespace ltsg::learn::internal
