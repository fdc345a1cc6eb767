// SPDX-License-Identifier: MIT
#include "ltsg/run/governor_factory.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "ltsg/common/errors.hpp"
#include "ltsg/governor/hybrid_governor.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/learn/network_predictor.hpp"
#include "ltsg/mpc/mpc_guidance.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/run/worker_pool.hpp"

namespace ltsg::run {

ScenarioModel::ScenarioModel(const config::Scenario& sc)
    : model_(GovernorModelOf(sc, governor::ClosedLoopModel(sc.chief, sc.closed_loop))) {
  if (sc.tsg.verification == governor::Verification::kCertified)
    certificate_ = std::make_unique<governor::TerminalCertificate>(model_, sc.certificate);
}
ScenarioModel::~ScenarioModel() = default;

GovernorInstance::GovernorInstance() = default;
GovernorInstance::GovernorInstance(GovernorInstance&&) noexcept = default;
GovernorInstance& GovernorInstance::operator=(GovernorInstance&&) noexcept = default;
GovernorInstance::~GovernorInstance() = default;

sim::MissionResult GovernorInstance::Fly(const governor::ClosedLoopModel& model,
                                         const State& deputy0,
                                         const sim::MissionOptions& options) const {
  if (guidance_) return sim::RunMission(model, *guidance_, deputy0, options);
  return sim::RunMission(model, governor_.get(), deputy0, options);
}

sim::DispersedStart DispersedStartOf(const config::Scenario& sc,
                                     const governor::ClosedLoopModel& model,
                                     std::uint64_t seed,
                                     std::uint64_t index,
                                     const std::atomic<bool>* cancel) {
  sim::DispersedStart d =
      sim::DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion, sc.tsg, seed, index, cancel);
  if (d.interrupted) throw Interrupted();
  if (!d.accepted)
    throw InputError(sc.source, "dispersion.max_draws",
                     fmt::format("no feasible dispersed start for run {} of seed {} in {} draws",
                                 index, seed, d.draws));
  return d;
}

void CheckGovernorName(const std::string& name) {
  if (name != "tsg" && name != "ltsg" && name != "none" && name != "mpc")
    throw InputError("--governor", name, "unknown governor (available: tsg, ltsg, none, mpc)");
}

GovernorInstance MakeGovernor(const std::string& name,
                              const config::Scenario& sc,
                              const governor::ClosedLoopModel& model,
                              const governor::TerminalCertificate* certificate,
                              const learn::PredictorModel* predictor_model) {
  CheckGovernorName(name);
  GovernorInstance g;
  if (name == "tsg") {
    g.governor_ = std::make_unique<governor::TsgGovernor>(model, sc.tsg, certificate);
  } else if (name == "ltsg") {
    if (predictor_model == nullptr)
      throw std::invalid_argument("MakeGovernor: ltsg needs a predictor model");
    g.predictor_ = std::make_unique<learn::NetworkPredictor>(*predictor_model, sc.inference);
    g.governor_ = std::make_unique<governor::HybridGovernor>(model, *g.predictor_,
                                                             HybridOptionsOf(sc), certificate);
  } else if (name == "mpc") {
    if (sc.mission.faults.PlantFaulty())
      throw InputError(sc.source, "faults",
                       "--governor mpc flies the nominal plant only; remove the plant faults or "
                       "fly tsg, ltsg (docs/peers.md)");
    g.guidance_ = std::make_unique<mpc::MpcGuidance>(model, sc.mpc);
  }
  return g;
}

std::optional<learn::PredictorModel> PredictorModelFor(const std::vector<std::string>& governors,
                                                       const config::Scenario& sc,
                                                       const std::string& models_dir) {
  if (std::find(governors.begin(), governors.end(), "ltsg") == governors.end()) return std::nullopt;
  return io::ReadModel(models_dir.empty() ? run::DefaultModelDir(sc) : models_dir, &sc);
}

}  // namespace ltsg::run
