// SPDX-License-Identifier: MIT
#include "testing/fixtures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>

#include "ltsg/io/config_files.hpp"
#include "ltsg/sim/dispersion.hpp"

namespace ltsg::testing {

double TestScale() {
  const char* s = std::getenv("LTSG_TEST_SCALE");
  return s != nullptr ? std::clamp(std::atof(s), 0.01, 100.0) : 1.0;
}

int ScaledCases(int n, int at_least) {
  return std::max(at_least, static_cast<int>(std::lround(n * TestScale())));
}

std::string SourcePath(const std::string& relative) {
  return std::string(LTSG_SOURCE_DIR) + "/" + relative;
}

const config::Scenario& ShippedScenario(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<config::Scenario>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[name];
  if (!slot)
    slot = std::make_unique<config::Scenario>(
        io::LoadScenario(SourcePath("scenarios/" + name + ".toml")));
  return *slot;
}

const governor::ClosedLoopModel& ShippedModel(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<governor::ClosedLoopModel>> cache;
  const config::Scenario& sc = ShippedScenario(name);
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[name];
  if (!slot) slot = std::make_unique<governor::ClosedLoopModel>(sc.chief, sc.closed_loop);
  return *slot;
}

const governor::TerminalCertificate& ShippedCertificate(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<governor::TerminalCertificate>> cache;
  const governor::ClosedLoopModel& model = ShippedModel(name);
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[name];
  if (!slot)
    slot =
        std::make_unique<governor::TerminalCertificate>(model, ShippedScenario(name).certificate);
  return *slot;
}

State NominalDeputy(const std::string& name) {
  return sim::NominalStart(ShippedModel(name), 0, ShippedScenario(name).deputy_mean);
}

}  // namespace ltsg::testing
