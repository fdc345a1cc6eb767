// SPDX-License-Identifier: MIT
// What the network adds to the lanes (docs/learning.md, "Candidates in lanes"): for `--runs`
// dispersed starts of seed `--seed`, the TSG, the L-TSG with `--lanes` lanes, and the same
// hybrid governor with a predictor that never proposes (every update then tries only the
// ladder). Delta-V, bisections avoided, mean update time, who moved the shift; and the share of
// the TSG's updates that keep its shift, with what it implies for a perfect network under the
// rule's N1: it proposes the TSG's shift, so every kept one counts as unchanged, and every N1
// in a row call a bisection.
//
//   ltsg_lanes_ablation SCENARIO [--lanes 4] [--runs 100] [--seed 1] [--paper-rule 1]
#include <fmt/format.h>

#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "ltsg/governor/hybrid_governor.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/sim/mission.hpp"

namespace {

using namespace ltsg;

class NoPrediction final : public governor::ShiftPredictor {
 public:
  void Reset() override {}
  void Observe(double, const State&, const State&, double) override {}
  governor::ShiftPrediction Predict() override { return {}; }
};

struct Row {
  long docked = 0, violations = 0, active = 0, bisections = 0, learned = 0, ladder = 0;
  long kept = 0, oracle_bisections = 0;  // TSG only
  double dv = 0.0, time = 0.0;
  void Add(const sim::MissionResult& m) {
    docked += m.contact_time_s ? 1 : 0;
    violations += m.violations;
    active += m.active_updates;
    bisections += m.bisection_updates;
    learned += m.learned_verified;
    ladder += m.ladder_verified;
    dv += m.delta_v_km_s;
    time += m.update_time_sum_s;
  }
  void CountKept(const sim::MissionResult& m, int n1) {
    long run = 0;
    for (const governor::UpdateSummary& u : m.updates) {
      if (u.t_back_prev_s == 0.0) continue;  // finished: no proposal
      if (u.t_back_s == u.t_back_prev_s) {
        ++kept;
        if (++run == n1) ++oracle_bisections, run = 0;
      } else {
        run = 0;
      }
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: {} SCENARIO [--lanes L] [--runs N] [--seed S] [--paper-rule 1]\n",
               argv[0]);
    return 2;
  }
  int lanes = 4, runs = 100;
  bool paper = false;
  std::uint64_t seed = 1;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--lanes") == 0) lanes = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--runs") == 0) runs = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--seed") == 0) seed = std::strtoull(argv[i + 1], nullptr, 10);
    if (std::strcmp(argv[i], "--paper-rule") == 0) paper = std::atoi(argv[i + 1]) != 0;
  }
  std::vector<std::string> set = {fmt::format("learning.hybrid_lanes={}", lanes)};
  if (paper) {
    set.insert(set.end(), {"learning.hybrid_n1=5", "learning.hybrid_n2=3",
                           "learning.hybrid_extrapolate=false"});
  }
  const config::Scenario sc = io::LoadScenario(argv[1], set);
  const run::ScenarioModel m(sc);
  const std::optional<learn::PredictorModel> pm = run::PredictorModelFor({"ltsg"}, sc, "");
  Row tsg, ltsg, ladder;
  for (int r = 0; r < runs; ++r) {
    const State x0 = run::DispersedStartOf(sc, m.model(), seed, r).deputy_eci;
    sim::MissionOptions mo = run::MissionOptionsOf(sc, seed, static_cast<std::uint64_t>(r));
    mo.record_trajectory = false;
    const sim::MissionResult t =
        run::MakeGovernor("tsg", sc, m.model(), m.certificate()).Fly(m.model(), x0, mo);
    tsg.Add(t);
    tsg.CountKept(t, sc.hybrid.n1);
    ltsg.Add(
        run::MakeGovernor("ltsg", sc, m.model(), m.certificate(), &*pm).Fly(m.model(), x0, mo));
    NoPrediction none;
    governor::HybridGovernor g(m.model(), none, run::HybridOptionsOf(sc), m.certificate());
    ladder.Add(sim::RunMission(m.model(), &g, x0, mo));
  }
  fmt::print(
      "| governor ({} lanes{}) | docked | violations | delta-V (km/s) | / TSG | bisections "
      "avoided | mean update (ms) | TSG / it | shifts moved by network / ladder |\n"
      "|---|---|---|---|---|---|---|---|---|\n",
      lanes, paper ? ", paper rule" : "");
  for (const auto& [name, row] :
       {std::pair{"TSG", &tsg}, std::pair{"L-TSG", &ltsg}, std::pair{"ladder only", &ladder}}) {
    const double ms = 1e3 * row->time / static_cast<double>(row->active);
    const double tsg_ms = 1e3 * tsg.time / static_cast<double>(tsg.active);
    fmt::print(
        "| {} | {}/{} | {} | {:.3f} | {:.3f} | {:.1f} % | {:.3f} | {:.2f}x | {} / {} |\n", name,
        row->docked, runs, row->violations, row->dv / runs, row->dv / tsg.dv,
        100.0 * (1.0 - static_cast<double>(row->bisections) / static_cast<double>(row->active)), ms,
        tsg_ms / ms, row->learned, row->ladder);
  }
  const double active = static_cast<double>(tsg.active);
  fmt::print(
      "\nTSG updates that keep the shift: {:.1f} %; a perfect network under N1 = {} would still "
      "bisect at {:.1f} % of the updates (bisections avoided <= {:.1f} %)\n",
      100.0 * static_cast<double>(tsg.kept) / active, sc.hybrid.n1,
      100.0 * static_cast<double>(tsg.oracle_bisections) / active,
      100.0 * (1.0 - static_cast<double>(tsg.oracle_bisections) / active));
  return 0;
}
