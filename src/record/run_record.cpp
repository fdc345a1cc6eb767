// SPDX-License-Identifier: MIT
#include "ltsg/record/run_record.hpp"

#include "ltsg/record/trajectory_table.hpp"

namespace ltsg::record {

RunRecord RecordOfMission(const std::string& scenario_hash,
                          const MissionLabel& label,
                          const sim::MissionResult& m) {
  RunRecord r;
  r.run_index = label.run_index.value_or(0);
  r.seed = label.seed;
  r.governor = label.governor;
  r.scenario_hash = scenario_hash;
  r.draws = label.draws;
  r.deputy_eci = m.initial_deputy;
  if (!m.trajectory.empty()) r.relative_eci = m.initial_deputy - m.trajectory.front().chief;
  static_cast<sim::MissionOutcome&>(r) = m;
  r.trajectory_sha256 = TrajectorySha256(m.trajectory);
  for (const auto& u : m.updates) r.update_time_histogram.Add(u.time_s);
  for (const auto& p : m.plans) r.update_time_histogram.Add(p.time_s);
  return r;
}

}  // namespace ltsg::record
