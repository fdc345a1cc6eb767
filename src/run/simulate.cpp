// SPDX-License-Identifier: MIT
#include "ltsg/run/simulate.hpp"

#include <fmt/core.h>

#include <algorithm>

#include "ltsg/common/errors.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/sim/dispersion.hpp"

namespace ltsg::run {

void CheckGovernorList(const std::vector<std::string>& governors) {
  if (governors.empty()) throw InputError("--governor", "", "no governor given");
  for (auto g = governors.begin(); g != governors.end(); ++g) {
    CheckGovernorName(*g);
    if (std::find(governors.begin(), g, *g) != g) throw InputError("--governor", *g, "given twice");
  }
}

std::vector<std::string> ParseGovernorList(const std::string& list) {
  std::vector<std::string> out;
  for (std::size_t p = 0; p <= list.size();) {
    const std::size_t q = std::min(list.find(',', p), list.size());
    out.push_back(list.substr(p, q - p));
    p = q + 1;
  }
  CheckGovernorList(out);
  return out;
}

DeputyStart StartOf(const io::Scenario& sc,
                    const governor::ClosedLoopModel& model,
                    std::uint64_t seed,
                    std::optional<std::uint64_t> run_index) {
  if (run_index) {
    const sim::DispersedStart d = DispersedStartOf(sc, model, seed, *run_index);
    return {d.deputy_eci, d.draws};
  }
  const State deputy = sim::NominalStart(model, 0, sc.deputy_mean);
  const auto v = model.constraints().CheckState(model.ChiefAt(0), deputy);
  if (v != constraints::Violation::kNone) {
    throw InputError(
        sc.source, "deputy.dr_eci_km",
        fmt::format("the nominal initial state violates {} at t = 0", constraints::ToString(v)));
  }
  return {deputy, 1};
}

std::vector<FlownMission> Simulate(const io::Scenario& sc,
                                   const ScenarioModel& scenario_model,
                                   const SimulateOptions& options,
                                   const learn::PredictorModel* predictor_model) {
  CheckGovernorList(options.governors);
  const governor::ClosedLoopModel& model = scenario_model.model();
  const DeputyStart start = StartOf(sc, model, options.seed, options.run_index);
  sim::MissionOptions mission = MissionOptionsOf(sc, options.seed, options.run_index.value_or(0));
  mission.record_trajectory = options.record_trajectory;
  std::vector<FlownMission> flown;
  for (const std::string& g : options.governors) {
    const GovernorInstance gov =
        MakeGovernor(g, sc, model, scenario_model.certificate(), predictor_model);
    sim::MissionResult r = sim::RunMission(model, gov.get(), start.deputy_eci, mission);
    if (r.status == sim::MissionStatus::kInfeasibleStart)
      throw InputError(sc.source, options.run_index ? "dispersion" : "deputy.dr_eci_km", r.message);
    flown.push_back(
        {io::MissionLabel{g, options.seed, options.run_index, start.draws}, std::move(r)});
  }
  return flown;
}

}  // namespace ltsg::run
