// SPDX-License-Identifier: MIT
// One closed-loop mission (paper §V, SPEC §5): the plant flies the same closed loop the governor
// predicts, the governor updates every P_TSG, and the full time histories are recorded.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ltsg/constraints/constraint_set.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/governor/shift_governor.hpp"
#include "ltsg/sim/faults.hpp"
#include "ltsg/sim/mission_outcome.hpp"
#include "ltsg/sim/thrust_guidance.hpp"

namespace ltsg::sim {

struct MissionOptions {
  /// Mission length in Chief periods (> 0). Paper: 2.
  double duration_periods = 2.0;
  /// Governor update period in control steps (>= 1): P_TSG / dt. SPEC §2: 10 (LEO), 1 (Molniya).
  int update_every_steps = 10;
  /// Success thresholds at the end (SPEC §5).
  double success_distance_km = 1e-3;
  double success_speed_km_s = 1e-5;
  /// Keep one TrajectorySample per control step.
  bool record_trajectory = true;
  /// Plant faults; when faults.PlantFaulty() the mission flies the fault plant (faults.hpp).
  FaultOptions faults;
  /// Random stream of the faults: (fault_seed, fault_stream), one per run.
  std::uint64_t fault_seed = 0;
  std::uint64_t fault_stream = 0;
  /// Constraints that judge the executed trajectory; unset: the model's (the governor's) own.
  std::optional<constraints::ConstraintOptions> judge_constraints;
  void Validate() const;
};

/// One control step of the executed mission (ECI).
struct TrajectorySample {
  double t_s;
  State chief;
  State deputy;
  State virtual_target;
  Vector3 u_km_s2;
  double t_back_s;
  constraints::ConstraintValues h;
};

/// What a mission did: its outcome (mission_outcome.hpp: status, extremes, counters, timings)
/// and what only a flown mission has: the initial shift, the update and state histories.
struct MissionResult : MissionOutcome {
  int reanchors = 0;                   ///< fault plant: phase re-anchorings of the Chief model
  double reanchor_time_s = 0.0;        ///< and their total cost
  long reanchor_max_offset_steps = 0;  ///< largest |model step - plant step| they set
  State initial_deputy;
  governor::InitialShiftSummary initial_shift;
  std::vector<governor::UpdateSummary> updates;  ///< active updates, in order
  std::vector<GuidanceUpdate> plans;             ///< a thrust guidance's updates, in order
  std::vector<TrajectorySample> trajectory;      ///< if recorded
};

/// Flies one mission from the Deputy state `deputy0` at step 0. `governor` may be null: then
/// t_back = 0 throughout (the LQR flies straight at the Chief). Never throws for a failed or
/// infeasible mission: the status says what happened. Without plant faults the plant is the
/// model itself; with them, the true Chief and Deputy are integrated separately and the
/// controller and governor see the navigation estimate mapped into the model (faults.hpp).
MissionResult RunMission(const governor::ClosedLoopModel& model,
                         governor::ShiftGovernor* governor,
                         const State& deputy0,
                         const MissionOptions& options);

/// Flies one mission under a thrust guidance (the MPC peer) on the nominal plant: no shift,
/// t_back = 0 and the virtual target is the Chief; docked means contact (contact_time_s).
/// Throws std::invalid_argument when options.faults change the plant.
MissionResult RunMission(const governor::ClosedLoopModel& model,
                         ThrustGuidance& guidance,
                         const State& deputy0,
                         const MissionOptions& options);

}  // namespace ltsg::sim
