// SPDX-License-Identifier: MIT
// The learned governor (issues #6, #7): inference latency of every shipped phase model with the
// Eigen network and with LibTorch, and L-TSG against TSG updates over the same nominal mission.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <random>

#include "bench_fixtures.hpp"
#include "ltsg/governor/hybrid_governor.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/learn/lstm_predictor.hpp"
#include "ltsg/learn/trainer.hpp"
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

// Args: scenario, phase index, 0 = Eigen / 1 = LibTorch.
void BM_Inference(benchmark::State& state) {
  const char* name = kScenarioNames[state.range(0)];
  const learn::PredictorModel* m = ShippedPredictor(name);
  const std::size_t phase = static_cast<std::size_t>(state.range(1));
  if (m == nullptr || phase >= m->phases.size()) {
    state.SkipWithError("no such shipped model or phase (make models)");
    return;
  }
  const learn::PhaseModel& p = m->phases[phase];
  const int w = p.spec.window, f = p.weights.features, h = p.weights.hidden;
  const std::vector<double> x = Window(w, f);
  if (state.range(2) == 0) {
    learn::EigenNet net(p.weights);
    for (auto _ : state) benchmark::DoNotOptimize(net.Forward(x.data(), w));
  } else {
    const learn::TorchNet net(p.weights);
    for (auto _ : state) benchmark::DoNotOptimize(net.Forward(x.data(), w));
  }
  state.SetLabel(fmt::format("{} {} w={} h={} {}", name, learn::ToString(p.spec.kind), w, h,
                             state.range(2) ? "libtorch" : "eigen"));
  state.counters["multiply_adds"] = static_cast<double>(w) * 4.0 * h * (h + f);
}
BENCHMARK(BM_Inference)
    ->Args({0, 0, 0})
    ->Args({0, 1, 0})
    ->Args({0, 2, 0})
    ->Args({1, 0, 0})
    ->Args({1, 1, 0})
    ->Args({0, 0, 1})
    ->Args({0, 1, 1})
    ->Args({0, 2, 1})
    ->Args({1, 0, 1})
    ->Args({1, 1, 1})
    ->Unit(benchmark::kMicrosecond);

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
  governor::HybridOptions hybrid = io::HybridOptionsOf(sc);
  hybrid.tsg.verification =
      certified ? governor::Verification::kCertified : governor::Verification::kFull;
  sim::MissionResult r;
  for (auto _ : state) {
    if (learned) {
      learn::LstmPredictor predictor(*m);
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
  const double n = r.active_updates;
  AcceptedShareCounters(state, r, model.horizon_steps());
  state.counters["update_mean_ms"] = 1e3 * r.update_time_mean_s;
  state.counters["update_max_ms"] = 1e3 * r.update_time_max_s;
  state.counters["inference_ms"] = 1e3 * r.inference_time_s / n;
  state.counters["verification_ms"] = 1e3 * r.verification_time_s / n;
  state.counters["bisection_ms"] = 1e3 * r.bisection_time_s / n;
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
