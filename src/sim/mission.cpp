// SPDX-License-Identifier: MIT
#include "ltsg/sim/mission.hpp"

#include <algorithm>
#include <cmath>

#include "ltsg/common/check.hpp"

namespace ltsg::sim {

void MissionOptions::Validate() const {
  LTSG_CHECK_ARG(duration_periods > 0.0 && std::isfinite(duration_periods),
                 "mission.duration_periods must be > 0");
  LTSG_CHECK_ARG(update_every_steps >= 1, "governor update period must be >= 1 control step");
  LTSG_CHECK_ARG(success_distance_km > 0.0, "mission.success_distance_km must be > 0");
  LTSG_CHECK_ARG(success_speed_km_s > 0.0, "mission.success_speed_km_s must be > 0");
}

const char* ToString(MissionStatus s) {
  switch (s) {
    case MissionStatus::kSuccess:
      return "success";
    case MissionStatus::kInfeasibleStart:
      return "infeasible_start";
    case MissionStatus::kNotDocked:
      return "not_docked";
    case MissionStatus::kViolation:
      return "violation";
    case MissionStatus::kNonFinite:
      return "non_finite";
  }
  return "unknown";
}

MissionResult RunMission(const governor::ClosedLoopModel& model, governor::ShiftGovernor* gov,
                         const State& deputy0, const MissionOptions& options) {
  options.Validate();
  const constraints::ConstraintSet& cs = model.constraints();
  const double dt = model.dt_s();
  const long total = static_cast<long>(std::ceil(options.duration_periods * model.period_s() / dt));
  MissionResult r;
  r.initial_deputy = deputy0;
  if (options.record_trajectory) r.trajectory.reserve(static_cast<std::size_t>(total));

  double t_back = 0.0;
  if (gov != nullptr) {
    r.initial_shift = gov->Initialize(0, deputy0);
    if (!r.initial_shift.feasible) {
      r.status = MissionStatus::kInfeasibleStart;
      r.message = r.initial_shift.message;
      return r;
    }
    t_back = gov->t_back_s();
  }
  r.t_back_initial_s = t_back;
  if (t_back == 0.0) r.dock_time_s = 0.0;

  double time_sum = 0.0;
  State x = deputy0;
  for (long k = 0; k < total; ++k) {
    if (!x.allFinite()) {  // never command thrust from a NaN or infinite state
      r.status = MissionStatus::kNonFinite;
      r.message = "deputy state is not finite at t = " + std::to_string(model.TimeOfStep(k)) + " s";
      return r;
    }
    if (gov != nullptr && k > 0 && k % options.update_every_steps == 0 && !gov->finished()) {
      governor::UpdateSummary u = gov->Update(k, x);
      t_back = u.t_back_s;
      ++r.active_updates;
      if (u.ran_bisection) ++r.bisection_updates;
      r.predictions += u.predictions;
      r.prediction_steps += u.steps;
      r.accepted_predictions += u.accepted;
      r.accepted_steps += u.accepted_steps;
      r.certified_predictions += u.certified;
      r.rejected_steps += u.rejected_steps;
      switch (u.learned) {
        case governor::UpdateSummary::Learned::kVerified: ++r.learned_verified; break;
        case governor::UpdateSummary::Learned::kRejected: ++r.learned_rejected; break;
        case governor::UpdateSummary::Learned::kUnchanged: ++r.learned_unchanged; break;
        case governor::UpdateSummary::Learned::kHeld: ++r.learned_held; break;
        case governor::UpdateSummary::Learned::kNotUsed: break;
      }
      r.inference_time_s += u.inference_time_s;
      r.verification_time_s += u.verification_time_s;
      r.bisection_time_s += u.ran_bisection && u.learned == governor::UpdateSummary::Learned::kNotUsed
                                ? u.time_s
                                : u.bisection_time_s;
      time_sum += u.time_s;
      r.update_time_max_s = std::max(r.update_time_max_s, u.time_s);
      if (t_back == 0.0 && !r.dock_time_s) r.dock_time_s = model.TimeOfStep(k);
      r.updates.push_back(u);
    }
    const State chief = model.ChiefAt(k);
    State xv;
    const Vector3 u = model.Control(k, x, t_back, &xv);
    const constraints::ConstraintValues h = cs.Evaluate(chief, x, u);
    const bool violated = cs.CheckState(chief, x) != constraints::Violation::kNone ||
                          !cs.ThrustOk(u);
    if (violated) ++r.violations;
    if (!std::isnan(h.h1)) r.max_h1 = std::max(r.max_h1, h.h1);
    if (!std::isnan(h.h2)) r.max_h2_km_s2 = std::max(r.max_h2_km_s2, h.h2);
    if (!std::isnan(h.h3)) r.max_h3_km_s = std::max(r.max_h3_km_s, h.h3);
    if (options.record_trajectory) r.trajectory.push_back({model.TimeOfStep(k), chief, x, xv, u, t_back, h});
    r.delta_v_km_s += u.norm() * dt;
    x = model.Propagate(x, u);
    r.steps = k + 1;
  }
  if (!x.allFinite()) {
    r.status = MissionStatus::kNonFinite;
    r.message = "deputy state is not finite at the end";
    return r;
  }
  const State chief_end = model.ChiefAt(total);
  if (cs.CheckState(chief_end, x) != constraints::Violation::kNone) ++r.violations;
  r.final_distance_km = (Position(x) - Position(chief_end)).norm();
  r.final_rel_speed_km_s = (Velocity(x) - Velocity(chief_end)).norm();
  if (r.active_updates > 0) r.update_time_mean_s = time_sum / r.active_updates;

  const bool docked = r.dock_time_s.has_value();
  const bool close = r.final_distance_km <= options.success_distance_km &&
                     r.final_rel_speed_km_s <= options.success_speed_km_s;
  if (r.violations > 0) {
    r.status = MissionStatus::kViolation;
    r.message = std::to_string(r.violations) + " control steps violated a constraint";
  } else if (!docked) {
    r.status = MissionStatus::kNotDocked;
    r.message = "t_back never reached 0";
  } else if (!close) {
    r.status = MissionStatus::kNotDocked;
    r.message = "end state outside the success thresholds";
  } else {
    r.status = MissionStatus::kSuccess;
    r.message = "docked";
  }
  r.success = r.status == MissionStatus::kSuccess;
  return r;
}

}  // namespace ltsg::sim
