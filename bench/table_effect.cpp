// SPDX-License-Identifier: MIT
// What smaller governor tables do to the verdicts (docs/flight.md, "Memory"): the plant flies
// the scenario's default tables (the truth to ~1e-10 km) while the governor predicts with tables
// held in single precision or at a coarser node spacing (run::ExportedModelOf, what a governor
// file of those options holds), and its certificate is rebuilt on those tables. For `--runs`
// dispersed starts of seed `--seed`: updates whose shift differs from the default governor's,
// the largest difference, violations of the executed trajectory, docked runs, delta-V.
//
//   ltsg_table_effect SCENARIO [--governor tsg|ltsg] [--runs 100] [--seed 1]
//                     [--variants "gains single,step x2"]  (default: all)
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ltsg/governor/certificate.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/run/export_governor.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/sim/dispersion.hpp"
#include "ltsg/sim/mission.hpp"

namespace {

using namespace ltsg;

struct Variant {
  std::string name;
  run::ExportGovernorOptions options;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: {} SCENARIO [--governor tsg|ltsg] [--runs N] [--seed S]\n", argv[0]);
    return 2;
  }
  std::string governor = "tsg";
  int runs = 100;
  std::uint64_t seed = 1;
  std::string only;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--governor") == 0) governor = argv[i + 1];
    if (std::strcmp(argv[i], "--runs") == 0) runs = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--seed") == 0) seed = std::strtoull(argv[i + 1], nullptr, 10);
    if (std::strcmp(argv[i], "--variants") == 0) only = argv[i + 1];
  }
  const config::Scenario sc = io::LoadScenario(argv[1], {});
  const run::ScenarioModel plant(sc);
  const std::optional<learn::PredictorModel> pm = run::PredictorModelFor({governor}, sc, "");
  const learn::PredictorModel* pmp = pm ? &*pm : nullptr;
  using P = astro::TablePrecision;
  std::vector<Variant> variants = {{"default", {}}};
  auto add = [&](const char* name, P e, P g, double step) {
    run::ExportGovernorOptions o;
    o.ephemeris_precision = e;
    o.gains_precision = g;
    o.table_step_s = step;
    variants.push_back({name, o});
  };
  const double base = sc.closed_loop.table_step_s;
  add("gains single", P::kDouble, P::kSingle, 0.0);
  add("ephemeris single", P::kSingle, P::kDouble, 0.0);
  add("both single", P::kSingle, P::kSingle, 0.0);
  add("step x2", P::kDouble, P::kDouble, 2 * base);
  add("step x4", P::kDouble, P::kDouble, 4 * base);
  add("step x8", P::kDouble, P::kDouble, 8 * base);
  if (!only.empty())
    std::erase_if(variants, [&](const Variant& v) {
      return v.name != "default" &&
             ("," + only + ",").find("," + v.name + ",") == std::string::npos;
    });

  std::vector<sim::DispersedStart> starts;
  for (int r = 0; r < runs; ++r)
    starts.push_back(run::DispersedStartOf(sc, plant.model(), seed, r));
  std::vector<std::vector<governor::UpdateSummary>> reference(static_cast<std::size_t>(runs));
  fmt::print(
      "| tables | memory (eph + gains) | updates changed | largest shift change (s) | "
      "violating steps | worst h1, h3 (> 0: violated) | docked | delta-V / default |\n"
      "|---|---|---|---|---|---|---|---|\n");
  double dv_default = 0.0;
  for (const Variant& v : variants) {
    const governor::ClosedLoopModel model = run::ExportedModelOf(sc, v.options);
    const governor::TerminalCertificate cert(model, sc.certificate);
    long changed = 0, updates = 0, violations = 0, docked = 0;
    double largest = 0.0, dv = 0.0;
    double worst_h1 = -std::numeric_limits<double>::infinity(), worst_h3 = worst_h1;
    for (int r = 0; r < runs; ++r) {
      const run::GovernorInstance g = run::MakeGovernor(governor, sc, model, &cert, pmp);
      sim::MissionOptions mo = run::MissionOptionsOf(sc, seed, static_cast<std::uint64_t>(r));
      mo.record_trajectory = false;
      const sim::MissionResult m =
          g.Fly(plant.model(), starts[static_cast<std::size_t>(r)].deputy_eci, mo);
      violations += m.violations;
      docked += m.contact_time_s ? 1 : 0;
      dv += m.delta_v_km_s;
      if (m.max_h1) worst_h1 = std::max(worst_h1, *m.max_h1);
      if (m.max_h3_km_s) worst_h3 = std::max(worst_h3, *m.max_h3_km_s);
      auto& ref = reference[static_cast<std::size_t>(r)];
      if (v.name == "default") {
        ref = m.updates;
        continue;
      }
      // Compare the shift in force at every reference update step.
      std::size_t j = 0;
      double shift = m.t_back_initial_s;
      for (const governor::UpdateSummary& u : ref) {
        while (j < m.updates.size() && m.updates[j].step <= u.step) shift = m.updates[j++].t_back_s;
        ++updates;
        const double d = std::abs(shift - u.t_back_s);
        if (d != 0.0) ++changed;
        largest = std::max(largest, d);
      }
    }
    if (v.name == "default") dv_default = dv;
    fmt::print(
        "| {} | {:.2f} MB | {} | {:.3g} | {} | {:.2g}, {:.2g} | {}/{} | {:.4f} |\n", v.name,
        static_cast<double>(model.ephemeris().table_bytes() + model.gains().table_bytes()) / 1e6,
        v.name == "default" ? std::string("-") : fmt::format("{} of {}", changed, updates), largest,
        violations, worst_h1, worst_h3, docked, runs, dv / dv_default);
    std::fflush(stdout);
  }
  return 0;
}
