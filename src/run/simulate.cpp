// SPDX-License-Identifier: MIT
#include "ltsg/run/simulate.hpp"

#include <fmt/core.h>

#include <algorithm>

#include "ltsg/common/errors.hpp"
#include "ltsg/sim/dispersion.hpp"

namespace ltsg::run {

std::vector<std::string> ParseGovernorList(const std::string& list) {
  std::vector<std::string> out;
  for (std::size_t p = 0; p <= list.size();) {
    const std::size_t q = std::min(list.find(',', p), list.size());
    const std::string g = list.substr(p, q - p);
    CheckGovernorName(g);
    if (std::find(out.begin(), out.end(), g) != out.end())
      throw InputError("--governor", g, "given twice");
    out.push_back(g);
    p = q + 1;
  }
  return out;
}

std::vector<FlownMission> Simulate(const io::Scenario& sc,
                                   const ScenarioModel& scenario_model,
                                   const SimulateOptions& options,
                                   const learn::PredictorModel* predictor_model) {
  if (options.governors.empty()) throw InputError("--governor", "", "no governor given");
  for (std::size_t i = 0; i < options.governors.size(); ++i) {
    CheckGovernorName(options.governors[i]);
    if (std::find(options.governors.begin(), options.governors.begin() + static_cast<long>(i),
                  options.governors[i]) != options.governors.begin() + static_cast<long>(i))
      throw InputError("--governor", options.governors[i], "given twice");
  }
  const governor::ClosedLoopModel& model = scenario_model.model();

  State deputy0;
  int draws = 1;
  if (options.run_index) {
    const sim::DispersedStart d = sim::DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion,
                                                         sc.tsg, options.seed, *options.run_index);
    if (!d.accepted) {
      throw InputError(sc.source, "dispersion.max_draws",
                       fmt::format("no feasible dispersed start for run {} of seed {} in {} draws",
                                   *options.run_index, options.seed, d.draws));
    }
    deputy0 = d.deputy_eci;
    draws = d.draws;
  } else {
    deputy0 = sim::NominalStart(model, 0, sc.deputy_mean);
    const auto v = model.constraints().CheckState(model.ChiefAt(0), deputy0);
    if (v != constraints::Violation::kNone) {
      throw InputError(
          sc.source, "deputy.dr_eci_km",
          fmt::format("the nominal initial state violates {} at t = 0", constraints::ToString(v)));
    }
  }

  sim::MissionOptions mission =
      io::MissionOptionsOf(sc, options.seed, options.run_index.value_or(0));
  mission.record_trajectory = options.record_trajectory;
  std::vector<FlownMission> flown;
  for (const std::string& g : options.governors) {
    const GovernorInstance gov =
        MakeGovernor(g, sc, model, scenario_model.certificate(), predictor_model);
    sim::MissionResult r = sim::RunMission(model, gov.get(), deputy0, mission);
    if (r.status == sim::MissionStatus::kInfeasibleStart)
      throw InputError(sc.source, options.run_index ? "dispersion" : "deputy.dr_eci_km", r.message);
    flown.push_back({io::MissionLabel{g, options.seed, options.run_index, draws}, std::move(r)});
  }
  return flown;
}

}  // namespace ltsg::run
