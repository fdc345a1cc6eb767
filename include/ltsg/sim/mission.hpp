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
#include "ltsg/sim/mission_counters.hpp"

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

enum class MissionStatus {
  kSuccess,
  kInfeasibleStart,  ///< no feasible initial shift
  kNotDocked,        ///< t_back never reached 0, or the end state is outside the thresholds
  kViolation,        ///< a constraint was violated on the executed trajectory
  kNonFinite,        ///< the state became NaN or infinite; the mission was stopped
  kHardContact,      ///< contact faster than the soft-docking bound: a collision, not a docking
};
const char* ToString(MissionStatus s);

/// What a mission did: its outcome, its counters (mission_counters.hpp), timings and histories.
struct MissionResult : MissionCounters {
  MissionStatus status = MissionStatus::kNotDocked;
  bool success = false;
  std::string message;
  /// Maxima over evaluated steps (NaN-free); empty if no step was evaluated.
  std::optional<double> max_h1;
  std::optional<double> max_h2_km_s2;
  std::optional<double> max_h3_km_s;
  double final_distance_km = 0.0;
  double final_rel_speed_km_s = 0.0;
  double t_back_initial_s = 0.0;
  std::optional<double> dock_time_s;  ///< first time t_back = 0
  double delta_v_km_s = 0.0;          ///< sum |u_k| dt
  /// The first update (or docked start) flagged "no verified shift" (UpdateSummary::unverified):
  /// its time, and the time of the violation it predicted (when known). The runtime-assurance
  /// status, apart from the outcome: flagged() or verified throughout.
  std::optional<double> first_unverified_time_s;
  std::optional<double> predicted_violation_time_s;
  /// Time of the first executed step that violated a constraint.
  std::optional<double> first_violation_time_s;
  /// The first contact faster than the soft-docking bound (ConstraintSet::SoftContact): its time
  /// and relative speed, km/s. The mission is then a failure, status kHardContact.
  std::optional<double> hard_contact_time_s;
  double hard_contact_speed_km_s = 0.0;
  double inference_time_s = 0.0;  ///< sums over active updates
  double verification_time_s = 0.0;
  double bisection_time_s = 0.0;
  double update_time_mean_s = 0.0;
  double update_time_max_s = 0.0;
  long steps = 0;                      ///< control steps flown
  int reanchors = 0;                   ///< fault plant: phase re-anchorings of the Chief model
  double reanchor_time_s = 0.0;        ///< and their total cost
  long reanchor_max_offset_steps = 0;  ///< largest |model step - plant step| they set
  State initial_deputy;
  governor::InitialShiftSummary initial_shift;
  std::vector<governor::UpdateSummary> updates;  ///< active updates, in order
  std::vector<TrajectorySample> trajectory;      ///< if recorded
  bool flagged() const { return unverified_updates > 0; }
  double bisections_avoided() const {
    return active_updates == 0
               ? 0.0
               : 1.0 - static_cast<double>(bisection_updates) / static_cast<double>(active_updates);
  }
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

}  // namespace ltsg::sim
