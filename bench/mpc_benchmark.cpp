// SPDX-License-Identifier: MIT
// One MPC plan (docs/peers.md): building its LP and solving it by CLP, cold (crash basis) and
// warm (the previous plan's basis shifted by one step), on both shipped orbits, at the start of
// the approach and 30 plans into it.
#include <benchmark/benchmark.h>

#include "bench_fixtures.hpp"
#include "ltsg/mpc/mpc_guidance.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::bench {
namespace {

// The Deputy's state after `plans` plans of the nominal mission, and the guidance that flew them.
State StateAfter(const char* name, int plans, mpc::MpcGuidance* g) {
  const auto& model = Model(name);
  State x = sim::NominalStart(model, 0, Scenario(name).deputy_mean);
  long k = 0;
  for (int p = 0; p < plans; ++p) {
    const Vector3 u = g->Update(k, x).u_km_s2;
    for (int s = 0; s < g->period_steps(); ++s, ++k) x = model.Propagate(x, u);
  }
  return x;
}

// Arg 0: scenario; arg 1: plans flown before; arg 2: warm (1) or cold (0).
void BM_MpcPlan(benchmark::State& state) {
  const char* name = kScenarioNames[state.range(0)];
  const auto& sc = Scenario(name);
  const auto& model = Model(name);
  const int before = static_cast<int>(state.range(1));
  const bool warm = state.range(2) != 0;
  mpc::MpcGuidance g(model, sc.mpc);
  const State x = StateAfter(name, before, &g);
  const long k = static_cast<long>(before) * g.period_steps();
  const mpc::LinearProgram lp = mpc::BuildPlanLp(g.ProblemAt(k, x));
  // A solver holding the basis of the plan before this one (warm) or none (cold).
  mpc::LpSolver base(sc.mpc.max_iterations);
  const mpc::LinearProgram prev =
      mpc::BuildPlanLp(g.ProblemAt(k - g.period_steps(), StateAfter(name, before - 1, &g)));
  long iterations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    mpc::LpSolver solver(sc.mpc.max_iterations);
    if (warm) solver.Solve(prev, false);
    state.ResumeTiming();
    const mpc::LpResult r =
        solver.Solve(lp, warm, mpc::kColsPerStep, mpc::RowsPerStep(sc.mpc.cone_faces));
    benchmark::DoNotOptimize(r);
    if (r.status != mpc::LpResult::Status::kOptimal) state.SkipWithError("plan not optimal");
    iterations = r.iterations;
  }
  state.counters["iterations"] = static_cast<double>(iterations);
  state.counters["columns"] = lp.cols;
  state.counters["rows"] = lp.rows;
  state.SetLabel(std::string(name) + (warm ? " warm" : " cold") + " after " +
                 std::to_string(before) + " plans");
}
BENCHMARK(BM_MpcPlan)->ArgsProduct({{0, 1}, {1, 30}, {0, 1}})->Unit(benchmark::kMillisecond);

// Building one plan's LP (the Chief's states, 60 ZOH discretizations, the pyramids).
void BM_MpcBuildLp(benchmark::State& state) {
  const char* name = kScenarioNames[state.range(0)];
  const auto& model = Model(name);
  const mpc::MpcGuidance g(model, Scenario(name).mpc);
  const State x = sim::NominalStart(model, 0, Scenario(name).deputy_mean);
  for (auto _ : state) {
    const mpc::LinearProgram lp = mpc::BuildPlanLp(g.ProblemAt(0, x));
    benchmark::DoNotOptimize(lp);
  }
  state.SetLabel(name);
}
BENCHMARK(BM_MpcBuildLp)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ltsg::bench
