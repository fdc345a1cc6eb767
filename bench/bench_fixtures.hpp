// SPDX-License-Identifier: MIT
// Shared benchmark fixtures: shipped scenarios and their models, built once (Pinocchio-style).
#pragma once

#include <map>
#include <memory>
#include <string>

#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/io/scenario_config.hpp"
#include "ltsg/sim/dispersion.hpp"

namespace ltsg::bench {

inline const io::Scenario& Scenario(const std::string& name) {
  static std::map<std::string, std::unique_ptr<io::Scenario>> cache;
  auto& slot = cache[name];
  if (!slot)
    slot = std::make_unique<io::Scenario>(
        io::LoadScenario(std::string(LTSG_SOURCE_DIR) + "/scenarios/" + name + ".toml"));
  return *slot;
}

inline const governor::ClosedLoopModel& Model(const std::string& name) {
  static std::map<std::string, std::unique_ptr<governor::ClosedLoopModel>> cache;
  auto& slot = cache[name];
  if (!slot) slot = std::make_unique<governor::ClosedLoopModel>(Scenario(name).chief, Scenario(name).closed_loop);
  return *slot;
}

inline const governor::TerminalCertificate& Certificate(const std::string& name) {
  static std::map<std::string, std::unique_ptr<governor::TerminalCertificate>> cache;
  auto& slot = cache[name];
  if (!slot) slot = std::make_unique<governor::TerminalCertificate>(Model(name), Scenario(name).certificate);
  return *slot;
}

inline const char* kScenarioNames[] = {"leo", "molniya"};

}  // namespace ltsg::bench
