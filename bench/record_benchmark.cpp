// SPDX-License-Identifier: MIT
// What a campaign run costs beyond its mission under --retain summary (docs/results.md,
// "Trajectory hash"): before, the trajectory was formatted as CSV and the text hashed by a
// hand-written SHA-256; now its binary values stream into OpenSSL's SHA-256. Both make the run
// record; compare each with BM_RecordedMission (the LEO TSG mission a campaign flies).
#include <benchmark/benchmark.h>

#include "bench_fixtures.hpp"
#include "ltsg/governor/tsg_bisection.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/io/results_file.hpp"
#include "reference_sha256.hpp"

namespace ltsg::bench {
namespace {

sim::MissionResult FlyLeo() {
  const auto& sc = Scenario("leo");
  const auto& model = Model("leo");
  governor::TsgGovernor gov(model, sc.tsg, &Certificate("leo"));
  return sim::RunMission(model, &gov, sim::NominalStart(model, 0, sc.deputy_mean), sc.mission);
}

const sim::MissionResult& LeoMission() {
  static const sim::MissionResult m = FlyLeo();
  return m;
}

void BM_RecordedMission(benchmark::State& state) {
  for (auto _ : state) {
    sim::MissionResult m = FlyLeo();
    benchmark::DoNotOptimize(m);
  }
  state.SetLabel("leo tsg nominal, trajectory recorded");
}
BENCHMARK(BM_RecordedMission)->Unit(benchmark::kMillisecond)->Iterations(3);

// Arg 0: the former path (CSV text, software SHA-256); 1: streamed binary values, OpenSSL.
void BM_RunRecordBeyondMission(benchmark::State& state) {
  const sim::MissionResult& m = LeoMission();
  const record::MissionLabel label{"tsg", 1, 0, 1};
  for (auto _ : state) {
    record::RunRecord r;
    if (state.range(0) == 0) {
      r = record::RecordOfMission(Scenario("leo").hash, label, m);
      r.trajectory_sha256 = reference::Sha256Hex(io::TrajectoryCsv(m));
    } else {
      r = record::RecordOfMission(Scenario("leo").hash, label, m);
    }
    std::string text = io::RunRecordFileText(r);
    benchmark::DoNotOptimize(text);
  }
  const double bytes = static_cast<double>(m.trajectory.size()) * record::kTrajectoryColumns * 8.0;
  state.counters["trajectory_rows"] = static_cast<double>(m.trajectory.size());
  state.counters["hashed_MB"] = bytes / 1e6;
  state.SetLabel(state.range(0) == 0 ? "before: CSV + software SHA-256"
                                     : "now: binary values + OpenSSL SHA-256");
}
BENCHMARK(BM_RunRecordBeyondMission)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The hash alone: bytes per second against the machine's SHA-256 throughput (openssl speed).
void BM_TrajectoryHash(benchmark::State& state) {
  const sim::MissionResult& m = LeoMission();
  for (auto _ : state) {
    std::string h = record::TrajectorySha256(m.trajectory);
    benchmark::DoNotOptimize(h);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(m.trajectory.size()) *
                          record::kTrajectoryColumns * 8);
}
BENCHMARK(BM_TrajectoryHash)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ltsg::bench
