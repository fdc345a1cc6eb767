// SPDX-License-Identifier: MIT
// The hot path: one closed-loop prediction (full horizon = accepted, early exit = rejected)
// and one bisection update, for both orbits.
#include <benchmark/benchmark.h>

#include <string>

#include "bench_fixtures.hpp"
#include "ltsg/governor/prediction.hpp"
#include "ltsg/governor/tsg_bisection.hpp"
#include "ltsg/run/export_governor.hpp"

namespace ltsg::bench {
namespace {

// A Deputy on its virtual target X_c(0 + s): every step is simulated (accepted, full horizon).
void FullHorizon(benchmark::State& state, const governor::ClosedLoopModel& model) {
  const double s = -6.0;
  const State x0 = model.ephemeris().StateAt(s);
  long steps = 0;
  for (auto _ : state) {
    const governor::PredictionResult p = governor::PredictClosedLoop(model, 0, x0, s);
    benchmark::DoNotOptimize(p);
    if (!p.feasible) state.SkipWithError("prediction unexpectedly infeasible");
    steps += p.steps;
  }
  state.counters["steps"] = model.horizon_steps();
  state.counters["ns_per_step"] = benchmark::Counter(
      static_cast<double>(steps) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_PredictionFullHorizon(benchmark::State& state) {
  FullHorizon(state, Model(kScenarioNames[state.range(0)]));
  state.SetLabel(kScenarioNames[state.range(0)]);
}
BENCHMARK(BM_PredictionFullHorizon)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The same prediction on tables held in single precision (docs/flight.md, "Memory"): range(1)
// 0 = double (the default path), 1 = single gains, 2 = single gains and ephemeris.
void BM_PredictionTablePrecision(benchmark::State& state) {
  using P = astro::TablePrecision;
  run::ExportGovernorOptions o;
  o.ephemeris_precision = state.range(1) == 2 ? P::kSingle : P::kDouble;
  o.gains_precision = state.range(1) >= 1 ? P::kSingle : P::kDouble;
  const char* name = kScenarioNames[state.range(0)];
  FullHorizon(state, run::ExportedModelOf(Scenario(name), o));
  static const char* const kLabels[] = {" double", " gains single", " all single"};
  state.SetLabel(std::string(name) + kLabels[state.range(1)]);
}
BENCHMARK(BM_PredictionTablePrecision)
    ->ArgsProduct({{0, 1}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond);

// k candidate shifts from the same state in k lanes (PredictClosedLoopLanes), every lane the
// whole horizon: range(1) = k. ns_per_lane_step against BM_PredictionFullHorizon's ns_per_step
// is what a lane costs next to a prediction of its own (docs/learning.md, "Candidates in lanes").
void BM_PredictionLanes(benchmark::State& state) {
  const auto& model = Model(kScenarioNames[state.range(0)]);
  const int n = static_cast<int>(state.range(1));
  double shifts[governor::kMaxLanes];
  for (int i = 0; i < n; ++i) shifts[i] = -6.0 + 1e-3 * i;  // all verify: no lane stops early
  const State x0 = model.ephemeris().StateAt(shifts[0]);
  governor::PredictionResult results[governor::kMaxLanes];
  long steps = 0;
  for (auto _ : state) {
    governor::PredictClosedLoopLanes(model, 0, x0, {shifts, static_cast<std::size_t>(n)},
                                     model.horizon_steps(), nullptr,
                                     {results, static_cast<std::size_t>(n)});
    benchmark::DoNotOptimize(results);
    for (int i = 0; i < n; ++i) {
      if (!results[i].feasible) state.SkipWithError("lane unexpectedly infeasible");
      steps += results[i].steps;
    }
  }
  state.counters["lanes"] = n;
  state.counters["ns_per_lane_step"] = benchmark::Counter(
      static_cast<double>(steps) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(kScenarioNames[state.range(0)]);
}
BENCHMARK(BM_PredictionLanes)->ArgsProduct({{0, 1}, {1, 2, 4, 8}})->Unit(benchmark::kMicrosecond);

// The nominal start with t_back = 0: the LQR heads straight for the Chief and leaves the cone.
void BM_PredictionRejected(benchmark::State& state) {
  const auto& model = Model(kScenarioNames[state.range(0)]);
  const State x0 =
      sim::NominalStart(model, 0, Scenario(kScenarioNames[state.range(0)]).deputy_mean);
  int steps = 0;
  for (auto _ : state) {
    const governor::PredictionResult p = governor::PredictClosedLoop(model, 0, x0, 0.0);
    benchmark::DoNotOptimize(p);
    steps = p.steps;
  }
  state.SetLabel(kScenarioNames[state.range(0)]);
  state.counters["steps"] = steps;
}
BENCHMARK(BM_PredictionRejected)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The first TSG update of the nominal mission (one P_TSG after the start).
void BM_BisectionUpdate(benchmark::State& state) {
  const char* name = kScenarioNames[state.range(0)];
  const auto& model = Model(name);
  const auto& sc = Scenario(name);
  const State x0 = sim::NominalStart(model, 0, sc.deputy_mean);
  const governor::InitialShiftSummary init = governor::FindInitialShift(model, 0, x0, sc.tsg);
  const double t_back = init.t_back_s;
  const long k = sc.mission.update_every_steps;
  State x = x0;
  for (long j = 0; j < k; ++j) x = model.Propagate(x, model.Control(j, x, t_back));
  const governor::TsgBisection tsg(model, sc.tsg, &Certificate(name));
  governor::VerifiedShift start;
  start.Record(0, x0, t_back, init.prediction);
  governor::UpdateSummary last;
  for (auto _ : state) {
    governor::VerifiedShift held = start;
    last = tsg.Update(k, x, &held);
    benchmark::DoNotOptimize(last);
  }
  state.SetLabel(name);
  state.counters["predictions"] = last.predictions;
  state.counters["steps"] = static_cast<double>(last.steps);
}
BENCHMARK(BM_BisectionUpdate)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Keeping a shift verified one horizon ahead at an update, P_TSG after its acceptance: follow
// the prediction to the update and simulate its new tail (range(1) = 0), against a full
// re-verification from the state flown (range(1) = 1), in the paper's full verification.
void BM_KeptShiftVerification(benchmark::State& state) {
  const char* name = kScenarioNames[state.range(0)];
  const bool full = state.range(1) == 1;
  const auto& model = Model(name);
  const auto& sc = Scenario(name);
  const double s = -6.0;
  const State x0 = model.ephemeris().StateAt(s);  // on its virtual target: accepted
  const governor::PredictionResult p0 = governor::PredictClosedLoop(model, 0, x0, s);
  if (!p0.feasible) state.SkipWithError("prediction unexpectedly infeasible");
  const long k = sc.mission.update_every_steps;
  State x = x0;
  for (long j = 0; j < k; ++j) x = model.Propagate(x, model.Control(j, x, s));
  governor::VerifiedShift start;
  start.Record(0, x0, s, p0);
  long steps = 0;
  for (auto _ : state) {
    if (full) {
      const governor::PredictionResult p = governor::PredictClosedLoop(model, k, x, s);
      benchmark::DoNotOptimize(p);
      steps = p.steps;
    } else {
      governor::VerifiedShift held = start;
      long n = 0;
      if (!held.Follow(model, k, x, &n)) state.SkipWithError("the plant left the prediction");
      n += held.Extend(model, k + model.horizon_steps(), nullptr);
      benchmark::DoNotOptimize(held);
      steps = n;
    }
  }
  state.SetLabel(std::string(name) + (full ? " re-verify" : " extend"));
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_KeptShiftVerification)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ltsg::bench
