// SPDX-License-Identifier: MIT
// Whole nominal missions under the TSG (docs/performance.md: <= 5 s each) and the model build
// (ephemeris + one DARE per node).
#include <benchmark/benchmark.h>

#include "bench_fixtures.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::bench {
namespace {

void BM_ModelBuild(benchmark::State& state) {
  const auto& sc = Scenario(kScenarioNames[state.range(0)]);
  for (auto _ : state) {
    governor::ClosedLoopModel model(sc.chief, sc.closed_loop);
    benchmark::DoNotOptimize(model);
  }
  state.SetLabel(kScenarioNames[state.range(0)]);
}
BENCHMARK(BM_ModelBuild)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

// The terminal certificate of each scenario (docs/certificate.md): built once per model, by
// every campaign, dataset, simulate and test process that verifies with it.
void BM_CertificateBuild(benchmark::State& state) {
  const auto& sc = Scenario(kScenarioNames[state.range(0)]);
  const auto& model = Model(kScenarioNames[state.range(0)]);
  for (auto _ : state) {
    governor::TerminalCertificate cert(model, sc.certificate);
    benchmark::DoNotOptimize(cert);
  }
  state.SetLabel(kScenarioNames[state.range(0)]);
}
BENCHMARK(BM_CertificateBuild)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

// Arg 0: scenario; arg 1: verification (0 full, 1 certified), compared in one run
// (docs/certificate.md).
void BM_MissionNominalTsg(benchmark::State& state) {
  const char* name = kScenarioNames[state.range(0)];
  const auto& model = Model(name);
  const auto& sc = Scenario(name);
  sim::MissionOptions opts = sc.mission;
  opts.record_trajectory = false;
  governor::TsgOptions tsg = sc.tsg;
  tsg.verification =
      state.range(1) ? governor::Verification::kCertified : governor::Verification::kFull;
  const governor::TerminalCertificate& cert = Certificate(name);
  const State x0 = sim::NominalStart(model, 0, sc.deputy_mean);
  sim::MissionResult r;
  for (auto _ : state) {
    governor::TsgGovernor gov(model, tsg, &cert);
    r = sim::RunMission(model, &gov, x0, opts);
    benchmark::DoNotOptimize(r);
    if (!r.success) state.SkipWithError("nominal mission failed");
  }
  state.SetLabel(std::string(name) + (state.range(1) ? " certified" : " full"));
  const double accepted = static_cast<double>(r.accepted_predictions);
  const double rejected = static_cast<double>(r.predictions - r.accepted_predictions);
  state.counters["steps_per_accepted"] = static_cast<double>(r.accepted_steps) / accepted;
  state.counters["steps_per_rejected"] = static_cast<double>(r.rejected_steps) / rejected;
  AcceptedShareCounters(state, r, model.horizon_steps());
  state.counters["update_mean_ms"] = 1e3 * r.update_time_mean_s;
  state.counters["update_max_ms"] = 1e3 * r.update_time_max_s;
  state.counters["predictions_per_update"] =
      static_cast<double>(r.predictions) / static_cast<double>(r.active_updates);
  state.counters["steps_per_prediction"] =
      static_cast<double>(r.prediction_steps) / static_cast<double>(r.predictions);
}
BENCHMARK(BM_MissionNominalTsg)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

}  // namespace
}  // namespace ltsg::bench
