// SPDX-License-Identifier: MIT
#include "ltsg/run/scenario_options.hpp"

#include <filesystem>

namespace ltsg::run {

governor::ClosedLoopModel GovernorModelOf(const config::Scenario& s,
                                          const governor::ClosedLoopModel& nominal) {
  const auto& f = s.mission.faults;
  if (!f.Tightens()) return nominal;
  return nominal.WithConstraints(f.Tightened(s.closed_loop.constraints));
}

sim::MissionOptions MissionOptionsOf(const config::Scenario& s,
                                     std::uint64_t seed,
                                     std::uint64_t run_index) {
  sim::MissionOptions o = s.mission;
  o.fault_seed = seed ^ 0x6661756c7473ULL;  // "faults": a stream apart from the dispersion's
  o.fault_stream = run_index;
  o.judge_constraints = s.closed_loop.constraints;
  return o;
}

governor::HybridOptions HybridOptionsOf(const config::Scenario& s) { return {s.hybrid, s.tsg}; }

std::string DefaultModelDir(const config::Scenario& sc) {
  const std::filesystem::path scen_dir = std::filesystem::path(sc.source).parent_path();
  if (!sc.models_dir.empty()) {
    const std::filesystem::path p(sc.models_dir);
    return (p.is_absolute() ? p : scen_dir / p).lexically_normal().string();
  }
  return ((scen_dir.empty() ? std::filesystem::path(".") : scen_dir) / ".." / "models" / sc.name)
      .lexically_normal()
      .string();
}

}  // namespace ltsg::run
