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
};
const char* ToString(MissionStatus s);

struct MissionResult {
  MissionStatus status = MissionStatus::kNotDocked;
  bool success = false;
  std::string message;
  int violations = 0;  ///< control steps with any violation
  /// Fault plant: steps after the first contact (capture) that would violate h1 or h3.
  int post_capture_violations = 0;
  double max_h1 = -1e300;  ///< maxima over evaluated steps (NaN-free); -1e300 if never
  double max_h2_km_s2 = -1e300;
  double max_h3_km_s = -1e300;
  double final_distance_km = 0.0;
  double final_rel_speed_km_s = 0.0;
  double t_back_initial_s = 0.0;
  std::optional<double> dock_time_s;  ///< first time t_back = 0
  double delta_v_km_s = 0.0;          ///< sum |u_k| dt
  /// Updates that started or ended off t_back = 0 (SPEC §5: the active phase; a back-off from
  /// 0 makes the governor active again).
  int active_updates = 0;
  /// Updates at t_back = 0 that only kept its verification one horizon ahead (not active).
  int maintenance_updates = 0;
  int bisection_updates = 0;
  /// Updates (and a docked start) flagged "no verified shift" (UpdateSummary::unverified), and
  /// the first of them: its time, and the time of the violation it predicted (when known).
  /// The runtime-assurance status, apart from the outcome: flagged() or verified throughout.
  int unverified_updates = 0;
  std::optional<double> first_unverified_time_s;
  std::optional<double> predicted_violation_time_s;
  /// Updates whose prediction budget (TsgOptions::max_prediction_steps) ran out.
  int budget_limited_updates = 0;
  /// Time of the first executed step that violated a constraint.
  std::optional<double> first_violation_time_s;
  long predictions = 0;  ///< over active updates
  long prediction_steps = 0;
  long accepted_predictions = 0;  ///< verified (certified ones included)
  long accepted_steps = 0;
  long certified_predictions = 0;     ///< accepted early by the certificate
  long accepted_saturated_steps = 0;  ///< see UpdateSummary::accepted_saturated_steps
  long rejected_steps = 0;
  long extension_steps = 0;        ///< following and extending kept shifts, all updates
  long learned_verified = 0;       ///< hybrid: predicted shifts verified and used
  long learned_rejected = 0;       ///< hybrid: predicted shifts that failed verification
  long learned_unchanged = 0;      ///< hybrid: predictions that clipped to the held shift
  long learned_held = 0;           ///< hybrid: updates without a prediction (window not full)
  long extrapolated_verified = 0;  ///< hybrid: extrapolated shifts verified and used
  long extrapolated_rejected = 0;  ///< hybrid: extrapolated shifts that failed verification
  double inference_time_s = 0.0;   ///< sums over active updates
  double verification_time_s = 0.0;
  double bisection_time_s = 0.0;
  double update_time_mean_s = 0.0;
  double update_time_max_s = 0.0;
  long update_steps_max = 0;           ///< largest steps + extension_steps of an active update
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
    return active_updates == 0 ? 0.0
                               : 1.0 - static_cast<double>(bisection_updates) / active_updates;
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
