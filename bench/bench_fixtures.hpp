// SPDX-License-Identifier: MIT
// Shared benchmark fixtures: shipped scenarios and their models, built once (Pinocchio-style).
#pragma once

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/sim/dispersion.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::bench {

inline const config::Scenario& Scenario(const std::string& name) {
  static std::map<std::string, std::unique_ptr<config::Scenario>> cache;
  auto& slot = cache[name];
  if (!slot)
    slot = std::make_unique<config::Scenario>(
        io::LoadScenario(std::string(LTSG_SOURCE_DIR) + "/scenarios/" + name + ".toml"));
  return *slot;
}

inline const governor::ClosedLoopModel& Model(const std::string& name) {
  static std::map<std::string, std::unique_ptr<governor::ClosedLoopModel>> cache;
  auto& slot = cache[name];
  if (!slot)
    slot = std::make_unique<governor::ClosedLoopModel>(Scenario(name).chief,
                                                       Scenario(name).closed_loop);
  return *slot;
}

inline const governor::TerminalCertificate& Certificate(const std::string& name) {
  static std::map<std::string, std::unique_ptr<governor::TerminalCertificate>> cache;
  auto& slot = cache[name];
  if (!slot)
    slot = std::make_unique<governor::TerminalCertificate>(Model(name), Scenario(name).certificate);
  return *slot;
}

inline const char* kScenarioNames[] = {"leo", "molniya"};

/// Accepted verification steps as a share of the horizon, and their floor for any certificate
/// whose terminal set lies where the control is linear (docs/certificate.md).
inline void AcceptedShareCounters(benchmark::State& state,
                                  const sim::MissionResult& r,
                                  int horizon_steps) {
  const double steps = static_cast<double>(r.accepted_predictions) * horizon_steps;
  state.counters["accepted_share_of_horizon"] = static_cast<double>(r.accepted_steps) / steps;
  state.counters["saturated_share_of_horizon"] =
      static_cast<double>(r.accepted_saturated_steps) / steps;
}

}  // namespace ltsg::bench
