// SPDX-License-Identifier: MIT
// The learned governor: inference latency of every shipped phase model (the kernels on each
// instruction set and precision, the implementation they replaced, LibTorch), the L2 stream that
// bounds them, and L-TSG against TSG updates over the same nominal mission.
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <immintrin.h>

#include <random>

#include "bench_fixtures.hpp"
#include "ltsg/governor/hybrid_governor.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/learn/network_predictor.hpp"
#include "ltsg/learn/trainer.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::bench {
namespace {

const learn::PredictorModel* ShippedPredictor(const std::string& name) {
  static std::map<std::string, std::unique_ptr<learn::PredictorModel>> cache;
  auto& slot = cache[name];
  if (!slot) {
    try {
      slot = std::make_unique<learn::PredictorModel>(
          io::ReadModel(std::string(LTSG_SOURCE_DIR) + "/models/" + name, &Scenario(name)));
    } catch (const std::exception&) {
      return nullptr;
    }
  }
  return slot.get();
}

std::vector<double> Window(int steps, int features) {
  std::mt19937_64 g(1);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> x(static_cast<std::size_t>(steps * features));
  for (double& v : x) v = n(g);
  return x;
}

// The implementation the kernels replaced (kept as the benchmark's reference): per step two
// dynamically sized Eigen products and five scalar libm calls per hidden unit.
double ReferenceLstm(const learn::NetWeights& w, const double* x, int steps) {
  const Eigen::VectorXd scale = w.bn_weight.array() / (w.bn_running_var.array() + w.bn_eps).sqrt();
  const Eigen::VectorXd shift = w.bn_bias.array() - w.bn_running_mean.array() * scale.array();
  const Eigen::VectorXd bias = w.bias_ih + w.bias_hh;
  const Eigen::Index h = w.hidden;
  Eigen::VectorXd hs = Eigen::VectorXd::Zero(h), c = Eigen::VectorXd::Zero(h), xn, g;
  for (int t = 0; t < steps; ++t) {
    const Eigen::Map<const Eigen::VectorXd> xt(x + static_cast<std::ptrdiff_t>(t) * w.features,
                                               w.features);
    xn = xt.cwiseProduct(scale) + shift;
    g = bias;
    g.noalias() += w.weight_ih * xn;
    g.noalias() += w.weight_hh * hs;
    for (Eigen::Index j = 0; j < h; ++j) {
      const double i = 1.0 / (1.0 + std::exp(-g[j]));
      const double f = 1.0 / (1.0 + std::exp(-g[h + j]));
      const double gg = std::tanh(g[2 * h + j]);
      const double o = 1.0 / (1.0 + std::exp(-g[3 * h + j]));
      c[j] = f * c[j] + i * gg;
      hs[j] = o * std::tanh(c[j]);
    }
  }
  return 1.0 / (1.0 + std::exp(-(w.fc_weight.row(0).dot(hs) + w.fc_bias)));
}

// The ways one window is run: the reference above, LibTorch, and the kernels on each
// instruction set in each precision.
struct Impl {
  const char* name;
  int kind;  // 0 reference, 1 libtorch, 2 kernels
  learn::InstructionSet isa;
  learn::Precision precision;
};
constexpr Impl kImpls[] = {
    {"reference", 0, learn::InstructionSet::kPortable, learn::Precision::kDouble},
    {"libtorch", 1, learn::InstructionSet::kPortable, learn::Precision::kDouble},
    {"portable double", 2, learn::InstructionSet::kPortable, learn::Precision::kDouble},
    {"portable single", 2, learn::InstructionSet::kPortable, learn::Precision::kSingle},
    {"avx2 double", 2, learn::InstructionSet::kAvx2, learn::Precision::kDouble},
    {"avx2 single", 2, learn::InstructionSet::kAvx2, learn::Precision::kSingle},
    {"avx512 double", 2, learn::InstructionSet::kAvx512, learn::Precision::kDouble},
    {"avx512 single", 2, learn::InstructionSet::kAvx512, learn::Precision::kSingle},
};

// Args: scenario, phase index, implementation (kImpls). Counters: the multiply-adds and the
// bytes of weights the recurrence streams per window (the kernels' limit: BM_StreamL2).
void BM_Inference(benchmark::State& state) {
  const char* name = kScenarioNames[state.range(0)];
  const learn::PredictorModel* m = ShippedPredictor(name);
  const std::size_t phase = static_cast<std::size_t>(state.range(1));
  const Impl& impl = kImpls[state.range(2)];
  if (m == nullptr || phase >= m->phases.size()) {
    state.SkipWithError("no such shipped model or phase (make models)");
    return;
  }
  if (impl.kind == 2 && !learn::Supports(impl.isa)) {
    state.SkipWithError("this CPU lacks the instruction set");
    return;
  }
  const learn::PhaseModel& p = m->phases[phase];
  const int w = p.spec.window, f = p.weights.features, h = p.weights.hidden;
  const std::vector<double> x = Window(w, f);
  if (impl.kind == 0) {
    for (auto _ : state) benchmark::DoNotOptimize(ReferenceLstm(p.weights, x.data(), w));
  } else if (impl.kind == 1) {
    const learn::TorchNet net(p.weights);
    for (auto _ : state) benchmark::DoNotOptimize(net.Forward(x.data(), w));
  } else {
    learn::EigenNet net(p.weights, {impl.precision, impl.isa});
    for (auto _ : state) benchmark::DoNotOptimize(net.Forward(x.data(), w));
  }
  // The work a window needs: the input rows at every step, the recurrent rows from the second
  // (h_{-1} = 0). weight_bytes_per_second against BM_StreamL2 is the fraction of the limit.
  const double bytes_per_value = impl.precision == learn::Precision::kSingle ? 4.0 : 8.0;
  const double madds = 4.0 * h * (static_cast<double>(w) * f + static_cast<double>(w - 1) * h);
  state.SetLabel(
      fmt::format("{} {} w={} h={} {}", name, learn::ToString(p.spec.kind), w, h, impl.name));
  state.counters["multiply_adds"] = madds;
  state.counters["weight_bytes"] = madds * bytes_per_value;
  state.counters["weight_bytes_per_second"] =
      benchmark::Counter(madds * bytes_per_value, benchmark::Counter::kIsIterationInvariantRate,
                         benchmark::Counter::kIs1024);
}
BENCHMARK(BM_Inference)
    ->ArgsProduct({{0}, {0, 1, 2}, {0, 1, 2, 3, 4, 5, 6, 7}})
    ->ArgsProduct({{1}, {0, 1}, {0, 1, 2, 3, 4, 5, 6, 7}})
    ->Unit(benchmark::kMicrosecond);

// The limit of the LSTM kernels: their weights stream from L2 at every step (146 KB in double,
// 73 KB in single for F = 9, h = 64: more than L1 holds). Sums `range(0)` KB again and again with
// 32 independent accumulators, compiled for AVX-512 like the fastest kernels (range(1) = 1; 0 is
// the x86-64 baseline): bytes_per_second is the bandwidth one core reaches from L2 here.
double Sum(const double* a, std::size_t n, double* acc) {
  for (std::size_t i = 0; i + 32 <= n; i += 32)
    for (int k = 0; k < 32; ++k) acc[k] += a[i + static_cast<std::size_t>(k)];
  return acc[0];
}
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
// Eight independent 512-bit sums: two loads a cycle without a dependency stall.
__attribute__((target("avx512f"))) double SumAvx512(const double* a, std::size_t n, double* acc) {
  __m512d s[8];
  for (auto& v : s) v = _mm512_setzero_pd();
  for (std::size_t i = 0; i + 64 <= n; i += 64)
    for (int k = 0; k < 8; ++k) s[k] = _mm512_add_pd(s[k], _mm512_loadu_pd(a + i + 8 * k));
  for (int k = 1; k < 8; ++k) s[0] = _mm512_add_pd(s[0], s[k]);
  alignas(64) double lanes[8];
  _mm512_store_pd(lanes, s[0]);
  for (double v : lanes) acc[0] += v;
  return acc[0];
}
#else
double SumAvx512(const double* a, std::size_t n, double* acc) { return Sum(a, n, acc); }
#endif
void BM_StreamL2(benchmark::State& state) {
  const bool wide = state.range(1) == 1;
  if (wide && !learn::Supports(learn::InstructionSet::kAvx512)) {
    state.SkipWithError("this CPU lacks AVX-512");
    return;
  }
  const std::size_t n = static_cast<std::size_t>(state.range(0)) * 1024 / sizeof(double);
  std::vector<double> a(n, 1.0);
  double acc[32] = {};
  for (auto _ : state)
    benchmark::DoNotOptimize(wide ? SumAvx512(a.data(), n, acc) : Sum(a.data(), n, acc));
  state.SetLabel(wide ? "avx512" : "baseline");
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(n * sizeof(double)));
}
BENCHMARK(BM_StreamL2)->ArgsProduct({{73, 146}, {0, 1}});

// The feed-forward ablation network (random weights, F = 9: the LEO shapes, and Molniya's
// w = 100). Args: window, hidden, 0 = Eigen / 1 = LibTorch.
void BM_InferenceMlp(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1)), f = 9;
  const std::vector<double> r = Window(1, 2 * h * (w * f + h + 1) + 4 * f + h + 1);
  std::size_t k = 0;
  auto fill = [&](Eigen::Index rows, Eigen::Index cols) {
    Eigen::MatrixXd m(rows, cols);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = 0.1 * r[k++];
    return m;
  };
  learn::NetWeights net_w;
  net_w.architecture = learn::Architecture::kMlp;
  net_w.features = f;
  net_w.hidden = h;
  net_w.window = w;
  net_w.bn_weight = fill(f, 1);
  net_w.bn_bias = fill(f, 1);
  net_w.bn_running_mean = fill(f, 1);
  net_w.bn_running_var = Eigen::VectorXd::Ones(f);
  net_w.l1_weight = fill(h, static_cast<Eigen::Index>(w) * f);
  net_w.l1_bias = fill(h, 1);
  net_w.l2_weight = fill(h, h);
  net_w.l2_bias = fill(h, 1);
  net_w.fc_weight = fill(1, h);
  const std::vector<double> x = Window(w, f);
  if (state.range(2) == 0) {
    learn::EigenNet net(net_w);
    for (auto _ : state) benchmark::DoNotOptimize(net.Forward(x.data(), w));
  } else {
    const learn::TorchNet net(net_w);
    for (auto _ : state) benchmark::DoNotOptimize(net.Forward(x.data(), w));
  }
  state.SetLabel(fmt::format("mlp w={} h={} {}", w, h, state.range(2) ? "libtorch" : "eigen"));
  state.counters["multiply_adds"] = static_cast<double>(h) * (w * f + h + 1);
}
BENCHMARK(BM_InferenceMlp)
    ->Args({1, 64, 0})
    ->Args({3, 64, 0})
    ->Args({1, 128, 0})
    ->Args({100, 64, 0})
    ->Args({1, 64, 1})
    ->Args({3, 64, 1})
    ->Args({1, 128, 1})
    ->Args({100, 64, 1})
    ->Unit(benchmark::kMicrosecond);

// The nominal mission with the TSG (arg 1 = 0) and the L-TSG (1), with full (arg 2 = 0, the
// paper's setting) or certified (1) verification, all in one run.
void BM_MissionLtsgVsTsg(benchmark::State& state) {
  const char* name = kScenarioNames[state.range(0)];
  const auto& model = Model(name);
  const auto& sc = Scenario(name);
  const learn::PredictorModel* m = ShippedPredictor(name);
  const bool learned = state.range(1) == 1;
  if (learned && m == nullptr) {
    state.SkipWithError("no shipped model (make models)");
    return;
  }
  sim::MissionOptions opts = sc.mission;
  opts.record_trajectory = false;
  const State x0 = sim::NominalStart(model, 0, sc.deputy_mean);
  const bool certified = state.range(2) == 1;
  governor::HybridOptions hybrid = run::HybridOptionsOf(sc);
  hybrid.tsg.verification =
      certified ? governor::Verification::kCertified : governor::Verification::kFull;
  sim::MissionResult r;
  for (auto _ : state) {
    if (learned) {
      learn::NetworkPredictor predictor(*m);
      governor::HybridGovernor gov(model, predictor, hybrid, &Certificate(name));
      r = sim::RunMission(model, &gov, x0, opts);
    } else {
      governor::TsgGovernor gov(model, hybrid.tsg, &Certificate(name));
      r = sim::RunMission(model, &gov, x0, opts);
    }
    benchmark::DoNotOptimize(r);
    if (!r.success) state.SkipWithError("nominal mission failed");
  }
  state.SetLabel(std::string(name) + (learned ? " ltsg" : " tsg") +
                 (certified ? " certified" : " full"));
  const double n = static_cast<double>(r.active_updates);
  AcceptedShareCounters(state, r, model.horizon_steps());
  state.counters["update_mean_ms"] = 1e3 * r.update_time_mean_s;
  state.counters["update_max_ms"] = 1e3 * r.update_time_max_s;
  state.counters["inference_ms"] = 1e3 * r.inference_time_sum_s / n;
  state.counters["verification_ms"] = 1e3 * r.verification_time_sum_s / n;
  state.counters["bisection_ms"] = 1e3 * r.bisection_time_sum_s / n;
  state.counters["bisections_avoided"] = r.bisections_avoided();
  state.counters["delta_v_km_s"] = r.delta_v_km_s;
  state.counters["dock_time_s"] = r.dock_time_s.value_or(-1.0);
}
BENCHMARK(BM_MissionLtsgVsTsg)
    ->ArgsProduct({{0, 1}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace ltsg::bench
