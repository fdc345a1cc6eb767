// SPDX-License-Identifier: MIT
// Governors by name, as every command and campaign names them: "tsg" (the bisection TSG,
// SPEC §5), "ltsg" (the hybrid learned governor, SPEC §6), "none" (t_back = 0 throughout) and
// the peer "mpc" (fuel-optimal linear MPC commanding the thrust itself, docs/peers.md).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ltsg/config/scenario.hpp"
#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/governor/shift_governor.hpp"
#include "ltsg/learn/predictor_model.hpp"
#include "ltsg/sim/dispersion.hpp"
#include "ltsg/sim/mission.hpp"
#include "ltsg/sim/thrust_guidance.hpp"

namespace ltsg::run {

/// The model the governors of a scenario fly (its constraints tightened by [faults] when set,
/// run::GovernorModelOf) and its terminal certificate (null under full verification). Built once
/// and shared by every run; not movable, since the certificate refers to the model.
class ScenarioModel {
 public:
  explicit ScenarioModel(const config::Scenario& scenario);
  ScenarioModel(const ScenarioModel&) = delete;
  ScenarioModel& operator=(const ScenarioModel&) = delete;
  ~ScenarioModel();
  const governor::ClosedLoopModel& model() const { return model_; }
  const governor::TerminalCertificate* certificate() const { return certificate_.get(); }

 private:
  governor::ClosedLoopModel model_;
  std::unique_ptr<governor::TerminalCertificate> certificate_;
};

/// The dispersed start `index` of `seed` (SPEC §2), drawn through the feasibility filter. Throws
/// InputError naming dispersion.max_draws when no draw passes, and Interrupted (worker_pool.hpp)
/// when `cancel` is set meanwhile.
sim::DispersedStart DispersedStartOf(const config::Scenario& scenario,
                                     const governor::ClosedLoopModel& model,
                                     std::uint64_t seed,
                                     std::uint64_t index,
                                     const std::atomic<bool>* cancel = nullptr);

/// A governor and what it owns (the hybrid governor's predictor), or the thrust guidance of
/// "mpc". Movable, not copyable.
class GovernorInstance {
 public:
  GovernorInstance();
  GovernorInstance(GovernorInstance&&) noexcept;
  GovernorInstance& operator=(GovernorInstance&&) noexcept;
  ~GovernorInstance();
  /// The shift governor to fly; nullptr for "none" and "mpc".
  governor::ShiftGovernor* get() const { return governor_.get(); }
  /// The thrust guidance of "mpc"; nullptr otherwise.
  sim::ThrustGuidance* guidance() const { return guidance_.get(); }
  /// Flies one mission from `deputy0` with whichever this is (sim::RunMission).
  sim::MissionResult Fly(const governor::ClosedLoopModel& model,
                         const State& deputy0,
                         const sim::MissionOptions& options) const;

 private:
  friend GovernorInstance MakeGovernor(const std::string&,
                                       const config::Scenario&,
                                       const governor::ClosedLoopModel&,
                                       const governor::TerminalCertificate*,
                                       const learn::PredictorModel*);
  std::unique_ptr<governor::ShiftPredictor> predictor_;
  std::unique_ptr<governor::ShiftGovernor> governor_;
  std::unique_ptr<sim::ThrustGuidance> guidance_;
};

/// Throws InputError("--governor", name) unless name is "tsg", "ltsg", "none" or "mpc".
void CheckGovernorName(const std::string& name);

/// Builds a governor from the scenario's options. "ltsg" needs `predictor_model` (ReadModel);
/// `model` and `certificate` must outlive the instance. "mpc" throws InputError naming
/// [faults] when the scenario's faults change the plant (it flies the nominal plant only).
GovernorInstance MakeGovernor(const std::string& name,
                              const config::Scenario& scenario,
                              const governor::ClosedLoopModel& model,
                              const governor::TerminalCertificate* certificate,
                              const learn::PredictorModel* predictor_model = nullptr);

/// The predictor model "ltsg" flies when `governors` name it: read from models_dir ("" =
/// the scenario's default) and checked against the scenario; empty otherwise.
std::optional<learn::PredictorModel> PredictorModelFor(const std::vector<std::string>& governors,
                                                       const config::Scenario& scenario,
                                                       const std::string& models_dir);

}  // namespace ltsg::run
