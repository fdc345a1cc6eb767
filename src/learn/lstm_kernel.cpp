// SPDX-License-Identifier: MIT
// The LSTM kernels (lstm_kernel_internal.hpp). Plain C++ loops the compiler vectorizes; each
// entry point is compiled three times (x86-64 baseline, AVX2 + FMA, AVX-512) from one inline
// body, and BestIsa() picks one at run time, so the build stays portable.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "learn/lstm_kernel_internal.hpp"

#if defined(__x86_64__)
#include <xmmintrin.h>
#endif

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define LTSG_X86_DISPATCH 1
#define LTSG_INLINE inline __attribute__((always_inline))
#define LTSG_TARGET_AVX2 __attribute__((target("avx2,fma")))
#define LTSG_TARGET_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl,avx512bw,avx2,fma")))
#else
#define LTSG_X86_DISPATCH 0
#define LTSG_INLINE inline
#endif

namespace ltsg::learn::internal {
namespace {

// exp(x) = 2^k exp(r), r = x - k ln 2 (Cody-Waite split, |r| <= ln2 / 2), exp(r) by its Taylor
// polynomial: degree 12 in double (truncation < 2e-16 relative), 7 in float (< 6e-9). No branch
// and no call, so a loop of them vectorizes; inputs are clamped to the range where 2^k is normal.
LTSG_INLINE double Exp(double x) {
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 0.693145751953125;  // 21 bits: k * kLn2Hi is exact for |k| < 2^11
  constexpr double kLn2Lo = 1.4286068203094172e-06;
  constexpr double kShift = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  x = x < -708.0 ? -708.0 : (x > 709.0 ? 709.0 : x);
  const double t = x * kLog2e + kShift;
  const double k = t - kShift;
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  double p = 1.0 / 479001600.0;  // 1/12!
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // The low bits of t hold k; 2^k is k + 1023 in the exponent field.
  const std::int64_t ki = std::bit_cast<std::int64_t>(t) - std::bit_cast<std::int64_t>(kShift);
  return p * std::bit_cast<double>((ki + 1023) << 52);
}

LTSG_INLINE float Exp(float x) {
  constexpr float kLog2e = 1.44269504f;
  constexpr float kLn2Hi = 0.693359375f;  // 9 bits
  constexpr float kLn2Lo = -2.12194440e-4f;
  constexpr float kShift = 12582912.0f;  // 1.5 * 2^23
  x = x < -87.0f ? -87.0f : (x > 88.0f ? 88.0f : x);
  const float t = x * kLog2e + kShift;
  const float k = t - kShift;
  const float r = (x - k * kLn2Hi) - k * kLn2Lo;
  float p = 1.0f / 5040.0f;
  p = p * r + 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  p = p * r + 1.0f;
  const std::int32_t ki = std::bit_cast<std::int32_t>(t) - std::bit_cast<std::int32_t>(kShift);
  return p * std::bit_cast<float>((ki + 127) << 23);
}

template <typename T>
LTSG_INLINE T Sigmoid(T z) {
  return T(1) / (T(1) + Exp(-z));
}
// 1 - 2 / (1 + e^{2z}): absolute error a few ulp of 1 near 0, exact limits +-1.
template <typename T>
LTSG_INLINE T Tanh(T z) {
  return T(1) - T(2) / (T(1) + Exp(T(2) * z));
}

// gates = bias + sum_{j < n} input[j] w[j]: one register block of kBlock gates at a time, so
// the accumulators stay in registers while the weight rows stream.
template <typename T>
LTSG_INLINE void Gates(const LstmPlan<T>& p, int n, T* __restrict gates) {
  constexpr int kB = LstmPlan<T>::kBlock;
  const T* __restrict in = p.input.data();
  for (int b = 0; b < p.stride; b += kB) {
    T acc[kB];
    const T* __restrict bias = p.bias.data() + b;
    for (int i = 0; i < kB; ++i) acc[i] = bias[i];
    for (int j = 0; j < n; ++j) {
      const T v = in[j];
      const T* __restrict row = p.w.data() + static_cast<std::size_t>(j) * p.stride + b;
      for (int i = 0; i < kB; ++i) acc[i] += row[i] * v;
    }
    for (int i = 0; i < kB; ++i) gates[b + i] = acc[i];
  }
}

// Flushes subnormal results and inputs to zero for the kernel's duration (restoring the caller's
// mode after): a hidden state or cell decaying below 1e-38 in single precision otherwise costs
// a microcode assist per operation (the LEO near model ran 2x slower in single than in double).
class FlushSubnormals {
 public:
#if defined(__x86_64__)
  FlushSubnormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }  // FTZ | DAZ
  ~FlushSubnormals() { _mm_setcsr(saved_); }

 private:
  unsigned saved_;
#endif
};

template <typename T>
LTSG_INLINE void Forward(LstmPlan<T>* p, const double* x, int steps, double* h_out) {
  [[maybe_unused]] const FlushSubnormals flush;
  const int f = p->features, h = p->hidden;
  T* __restrict in = p->input.data();
  T* __restrict c = p->c.data();
  T* __restrict g = p->gates.data();
  T* __restrict hs = in + f;  // h_{t-1} lives in the input vector, after x_t
  for (int j = 0; j < h; ++j) hs[j] = c[j] = T(0);
  for (int t = 0; t < steps; ++t) {
    const double* xt = x + static_cast<std::ptrdiff_t>(t) * f;
    for (int k = 0; k < f; ++k) in[k] = static_cast<T>(xt[k] * p->bn_scale[k] + p->bn_shift[k]);
    // h_{-1} = 0: the first step needs only the input rows (adding 0 * w changes no bit).
    Gates(*p, t == 0 ? f : f + h, g);
    for (int j = 0; j < h; ++j) {
      const T ig = Sigmoid(g[j]);
      const T fg = Sigmoid(g[h + j]);
      const T gg = Tanh(g[2 * h + j]);
      const T og = Sigmoid(g[3 * h + j]);
      const T cj = fg * c[j] + ig * gg;
      c[j] = cj;
      hs[j] = og * Tanh(cj);
    }
  }
  for (int j = 0; j < h; ++j) h_out[j] = static_cast<double>(hs[j]);
}

void ForwardPortableD(LstmPlan<double>* p, const double* x, int s, double* h) {
  Forward(p, x, s, h);
}
void ForwardPortableF(LstmPlan<float>* p, const double* x, int s, double* h) {
  Forward(p, x, s, h);
}
#if LTSG_X86_DISPATCH
LTSG_TARGET_AVX2 void ForwardAvx2D(LstmPlan<double>* p, const double* x, int s, double* h) {
  Forward(p, x, s, h);
}
LTSG_TARGET_AVX2 void ForwardAvx2F(LstmPlan<float>* p, const double* x, int s, double* h) {
  Forward(p, x, s, h);
}
LTSG_TARGET_AVX512 void ForwardAvx512D(LstmPlan<double>* p, const double* x, int s, double* h) {
  Forward(p, x, s, h);
}
LTSG_TARGET_AVX512 void ForwardAvx512F(LstmPlan<float>* p, const double* x, int s, double* h) {
  Forward(p, x, s, h);
}
#endif

}  // namespace
}  // namespace ltsg::learn::internal

namespace ltsg::learn {
namespace {

InstructionSet DetectIsa() {
  using Isa = InstructionSet;
#if LTSG_X86_DISPATCH
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw"))
    return Isa::kAvx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return Isa::kAvx2;
#endif
  return Isa::kPortable;
}

}  // namespace

const char* ToString(InstructionSet isa) {
  switch (isa) {
    case InstructionSet::kPortable:
      return "portable";
    case InstructionSet::kAvx2:
      return "avx2";
    case InstructionSet::kAvx512:
      return "avx512";
  }
  return "?";
}

bool Supports(InstructionSet isa) {
  static const InstructionSet best = DetectIsa();
  return static_cast<int>(isa) <= static_cast<int>(best);
}

InstructionSet BestInstructionSet() {
  static const InstructionSet chosen = [] {
    InstructionSet isa = DetectIsa();
    if (const char* want = std::getenv("LTSG_ISA")) {
      for (InstructionSet i :
           {InstructionSet::kPortable, InstructionSet::kAvx2, InstructionSet::kAvx512})
        if (std::string_view(want) == ToString(i) && Supports(i)) isa = i;
    }
    return isa;
  }();
  return chosen;
}

}  // namespace ltsg::learn

namespace ltsg::learn::internal {

template <typename T>
LstmPlan<T>::LstmPlan(const NetWeights& nw, const double* scale, const double* shift)
    : features(nw.features),
      hidden(nw.hidden),
      stride((4 * nw.hidden + kBlock - 1) / kBlock * kBlock) {
  const int f = features, h = hidden;
  const std::size_t fs = static_cast<std::size_t>(f), hs = static_cast<std::size_t>(h);
  const std::size_t st = static_cast<std::size_t>(stride);
  bn_scale = AlignedArray<double>(fs);
  bn_shift = AlignedArray<double>(fs);
  w = AlignedArray<T>((fs + hs) * st);
  bias = AlignedArray<T>(st);
  gates = AlignedArray<T>(st);
  input = AlignedArray<T>(fs + hs);
  c = AlignedArray<T>(hs);
  for (std::size_t k = 0; k < fs; ++k) {
    bn_scale[k] = scale[k];
    bn_shift[k] = shift[k];
  }
  for (std::size_t r = 0; r < 4 * hs; ++r) {
    const auto ri = static_cast<Eigen::Index>(r);
    bias[r] = static_cast<T>(nw.bias_ih[ri] + nw.bias_hh[ri]);
    for (std::size_t k = 0; k < fs; ++k)
      w[k * st + r] = static_cast<T>(nw.weight_ih(ri, static_cast<Eigen::Index>(k)));
    for (std::size_t j = 0; j < hs; ++j)
      w[(fs + j) * st + r] = static_cast<T>(nw.weight_hh(ri, static_cast<Eigen::Index>(j)));
  }
}

template struct LstmPlan<double>;
template struct LstmPlan<float>;

// `isa` is one this CPU supports: EigenNet settles it once, at construction.
void LstmForward(Isa isa, LstmPlan<double>* p, const double* x, int steps, double* h_out) {
#if LTSG_X86_DISPATCH
  if (isa == Isa::kAvx512) return ForwardAvx512D(p, x, steps, h_out);
  if (isa == Isa::kAvx2) return ForwardAvx2D(p, x, steps, h_out);
#endif
  (void)isa;
  ForwardPortableD(p, x, steps, h_out);
}

void LstmForward(Isa isa, LstmPlan<float>* p, const double* x, int steps, double* h_out) {
#if LTSG_X86_DISPATCH
  if (isa == Isa::kAvx512) return ForwardAvx512F(p, x, steps, h_out);
  if (isa == Isa::kAvx2) return ForwardAvx2F(p, x, steps, h_out);
#endif
  (void)isa;
  ForwardPortableF(p, x, steps, h_out);
}

}  // namespace ltsg::learn::internal
