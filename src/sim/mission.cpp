// SPDX-License-Identifier: MIT
#include "ltsg/sim/mission.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "ltsg/astro/frames.hpp"
#include "ltsg/astro/j2.hpp"
#include "ltsg/common/check.hpp"
#include "ltsg/sim/fault_plant.hpp"

namespace ltsg::sim {

void MissionOptions::Validate() const {
  LTSG_CHECK_ARG(duration_periods > 0.0 && std::isfinite(duration_periods),
                 "mission.duration_periods must be > 0");
  LTSG_CHECK_ARG(update_every_steps >= 1, "governor update period must be >= 1 control step");
  LTSG_CHECK_ARG(success_distance_km > 0.0, "mission.success_distance_km must be > 0");
  LTSG_CHECK_ARG(success_speed_km_s > 0.0, "mission.success_speed_km_s must be > 0");
  faults.Validate();
  if (judge_constraints) judge_constraints->Validate();
}

namespace {

using Clock = std::chrono::steady_clock;

std::string FormatSeconds(double t_s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", t_s);
  return buf;
}

// Adds one update at model step `k_model` (mission time t_s) to the mission totals.
void RecordUpdate(const governor::UpdateSummary& u,
                  long k_model,
                  double t_s,
                  double dt,
                  MissionResult* r,
                  double* time_sum) {
  r->extension_steps += u.extension_steps;
  if (u.budget_limited) ++r->budget_limited_updates;
  if (u.unverified) {
    ++r->unverified_updates;
    if (!r->first_unverified_time_s) {
      r->first_unverified_time_s = t_s;
      if (u.predicted_violation_step)
        r->predicted_violation_time_s =
            t_s + static_cast<double>(*u.predicted_violation_step - k_model) * dt;
    }
  }
  if (u.t_back_prev_s == 0.0 && u.t_back_s == 0.0) {  // kept the zero shift verified
    ++r->maintenance_updates;
    return;
  }
  ++r->active_updates;
  if (u.ran_bisection) ++r->bisection_updates;
  if (u.termination == governor::UpdateSummary::Termination::kRecovered) ++r->recovered_updates;
  r->predictions += u.predictions;
  r->prediction_steps += u.steps;
  r->accepted_predictions += u.accepted;
  r->accepted_steps += u.accepted_steps;
  r->accepted_saturated_steps += u.accepted_saturated_steps;
  r->certified_predictions += u.certified;
  r->rejected_steps += u.rejected_steps;
  switch (u.learned) {
    case governor::UpdateSummary::Learned::kVerified:
      ++r->learned_verified;
      break;
    case governor::UpdateSummary::Learned::kRejected:
      ++r->learned_rejected;
      break;
    case governor::UpdateSummary::Learned::kUnchanged:
      ++r->learned_unchanged;
      break;
    case governor::UpdateSummary::Learned::kHeld:
      ++r->learned_held;
      break;
    case governor::UpdateSummary::Learned::kNotUsed:
      break;
  }
  using Extrapolation = governor::UpdateSummary::Extrapolation;
  if (u.extrapolation == Extrapolation::kVerified) ++r->extrapolated_verified;
  if (u.extrapolation == Extrapolation::kRejected) ++r->extrapolated_rejected;
  if (u.ladder == governor::UpdateSummary::Ladder::kVerified) ++r->ladder_verified;
  if (u.ladder == governor::UpdateSummary::Ladder::kRejected) ++r->ladder_rejected;
  if (u.candidate_scale > 1.0) ++r->lane_closer_verified;
  if (u.candidate_scale > 0.0 && u.candidate_scale < 1.0) ++r->lane_farther_verified;
  r->inference_time_sum_s += u.inference_time_s;
  r->verification_time_sum_s += u.verification_time_s;
  r->bisection_time_sum_s +=
      u.ran_bisection && u.learned == governor::UpdateSummary::Learned::kNotUsed
          ? u.time_s
          : u.bisection_time_s;
  *time_sum += u.time_s;
  r->update_time_sum_s += u.time_s;
  r->update_time_max_s = std::max(r->update_time_max_s, u.time_s);
  r->update_steps_max = std::max(r->update_steps_max, u.steps + u.extension_steps);
  r->updates.push_back(u);
}

std::string HardContactMessage(const MissionResult& r) {
  char speed[32];
  std::snprintf(speed, sizeof speed, "%.6g", r.hard_contact_speed_km_s);
  return "hard contact at t = " + FormatSeconds(r.hard_contact_time_s.value_or(0.0)) +
         " s: inside the contact radius at " + speed + " km/s, above the soft-docking bound";
}

// A start in hard contact: nothing is flown, the start is the end.
MissionResult StoppedAtStart(const State& chief, const State& deputy, MissionResult* r) {
  r->final_distance_km = (Position(deputy) - Position(chief)).norm();
  r->final_rel_speed_km_s = (Velocity(deputy) - Velocity(chief)).norm();
  r->status = MissionStatus::kHardContact;
  r->message = HardContactMessage(*r);
  r->success = false;
  return *r;
}

// Records the first hard contact (ConstraintSet::SoftContact); true when (xc, xd) is one.
bool HardContact(const constraints::ConstraintSet& cs,
                 double t_s,
                 const State& chief,
                 const State& deputy,
                 MissionResult* r) {
  if (!cs.InContact(chief, deputy) || cs.SoftContact(chief, deputy)) return false;
  if (!r->hard_contact_time_s) {
    r->hard_contact_time_s = t_s;
    r->hard_contact_speed_km_s = (Velocity(deputy) - Velocity(chief)).norm();
  }
  return true;
}

// Records the first soft contact; true when (xc, xd) is one.
bool RecordContact(const constraints::ConstraintSet& cs,
                   double t_s,
                   const State& chief,
                   const State& deputy,
                   MissionResult* r) {
  if (!cs.SoftContact(chief, deputy)) return false;
  if (!r->contact_time_s) r->contact_time_s = t_s;
  return true;
}

// Judges one executed control step; returns its constraint values. After capture only the
// thrust limit applies (h1, h3 are undefined once docked).
constraints::ConstraintValues RecordStep(const constraints::ConstraintSet& cs,
                                         double t_s,
                                         const State& chief,
                                         const State& x,
                                         const Vector3& u,
                                         MissionResult* r,
                                         bool captured = false) {
  constraints::ConstraintValues h = cs.Evaluate(chief, x, u);
  if (captured) {
    if (cs.CheckState(chief, x) != constraints::Violation::kNone) ++r->post_capture_violations;
    h.h1 = std::numeric_limits<double>::quiet_NaN();
    h.h3 = std::numeric_limits<double>::quiet_NaN();
    h.docked = true;
  }
  const bool violated =
      (!captured && cs.CheckState(chief, x) != constraints::Violation::kNone) || !cs.ThrustOk(u);
  if (violated) {
    ++r->violations;
    if (!r->first_violation_time_s) r->first_violation_time_s = t_s;
  }
  if (!std::isnan(h.h1)) r->max_h1 = std::max(r->max_h1.value_or(h.h1), h.h1);
  if (!std::isnan(h.h2)) r->max_h2_km_s2 = std::max(r->max_h2_km_s2.value_or(h.h2), h.h2);
  if (!std::isnan(h.h3)) r->max_h3_km_s = std::max(r->max_h3_km_s.value_or(h.h3), h.h3);
  return h;
}

// Final state check, success thresholds and status.
void Conclude(const constraints::ConstraintSet& cs,
              double t_end_s,
              const State& chief_end,
              const State& x,
              const MissionOptions& options,
              double time_sum,
              MissionResult* r,
              bool captured = false,
              bool guided = false) {
  if (!x.allFinite()) {
    r->status = MissionStatus::kNonFinite;
    r->message = "deputy state is not finite at the end";
    return;
  }
  if (!captured && cs.CheckState(chief_end, x) != constraints::Violation::kNone) {
    ++r->violations;
    if (!r->first_violation_time_s) r->first_violation_time_s = t_end_s;
  }
  r->final_distance_km = (Position(x) - Position(chief_end)).norm();
  r->final_rel_speed_km_s = (Velocity(x) - Velocity(chief_end)).norm();
  const long timed = guided ? r->lp_solves : r->active_updates;
  if (timed > 0) r->update_time_mean_s = time_sum / static_cast<double>(timed);

  // A shift governor has docked once t_back = 0; a thrust guidance once it made contact.
  const bool docked = guided ? r->contact_time_s.has_value() : r->dock_time_s.has_value();
  const bool close = r->final_distance_km <= options.success_distance_km &&
                     r->final_rel_speed_km_s <= options.success_speed_km_s;
  // What the governor said before it happened (SPEC §5: never an unflagged unverified shift).
  std::string flagged;
  if (r->first_unverified_time_s) {
    flagged = "; " + std::to_string(r->unverified_updates) +
              " updates flagged no verified shift, the first at t = " +
              FormatSeconds(*r->first_unverified_time_s) + " s";
    if (r->predicted_violation_time_s)
      flagged +=
          " (violation predicted at t = " + FormatSeconds(*r->predicted_violation_time_s) + " s)";
  }
  if (r->hard_contact_time_s) {
    r->status = MissionStatus::kHardContact;
    r->message = HardContactMessage(*r);
  } else if (r->violations > 0) {
    r->status = MissionStatus::kViolation;
    r->message = std::to_string(r->violations) + " control steps violated a constraint";
  } else if (!docked) {
    r->status = MissionStatus::kNotDocked;
    r->message = guided ? "no contact with the Chief" : "t_back never reached 0";
  } else if (!close) {
    r->status = MissionStatus::kNotDocked;
    r->message = "end state outside the success thresholds";
  } else {
    r->status = MissionStatus::kSuccess;
    r->message = "docked";
  }
  if (r->lp_relaxed > 0)
    flagged += "; " + std::to_string(r->lp_relaxed) +
               " plans were infeasible and flew the relaxed plan (cone rows priced)";
  if (r->plan_fallbacks > 0)
    flagged += "; " + std::to_string(r->plan_fallbacks) +
               " plan updates flew the fallback thrust, the first at t = " +
               FormatSeconds(r->first_fallback_time_s.value_or(0.0)) + " s";
  r->message += flagged;
  r->success = r->status == MissionStatus::kSuccess;
}

// Adds one planning update of a thrust guidance to the mission totals.
void RecordPlan(const GuidanceUpdate& g, double t_s, MissionResult* r, double* time_sum) {
  ++r->lp_solves;
  r->lp_iterations += g.iterations;
  r->lp_iterations_max = std::max(r->lp_iterations_max, g.iterations);
  if (g.solve == GuidanceUpdate::Solve::kInfeasible) ++r->lp_infeasible;
  if (g.solve == GuidanceUpdate::Solve::kIterationLimit) ++r->lp_iteration_limit;
  if (g.solve == GuidanceUpdate::Solve::kFailed) ++r->lp_failed;
  if (g.relaxed) ++r->lp_relaxed;
  if (g.fallback) {
    ++r->plan_fallbacks;
    if (!r->first_fallback_time_s) r->first_fallback_time_s = t_s;
  }
  if (g.outside_validity) ++r->outside_linearization;
  *time_sum += g.time_s;
  r->update_time_sum_s += g.time_s;
  r->update_time_max_s = std::max(r->update_time_max_s, g.time_s);
  r->plans.push_back(g);
}

// Initializes the governor; returns false (status set) when no initial shift is feasible.
bool StartGovernor(governor::ShiftGovernor* gov,
                   long k0,
                   const State& x0,
                   double dt,
                   MissionResult* r,
                   double* t_back) {
  *t_back = 0.0;
  if (gov != nullptr) {
    r->initial_shift = gov->Initialize(k0, x0);
    if (r->initial_shift.unverified) {  // a docked start whose zero shift does not verify
      ++r->unverified_updates;
      r->first_unverified_time_s = 0.0;
      const governor::PredictionResult& p = r->initial_shift.prediction;
      if (p.violation_step >= 0) r->predicted_violation_time_s = p.violation_step * dt;
    }
    if (!r->initial_shift.feasible) {
      r->status = MissionStatus::kInfeasibleStart;
      r->message = r->initial_shift.message;
      return false;
    }
    *t_back = gov->t_back_s();
  }
  r->t_back_initial_s = *t_back;
  if (*t_back == 0.0) r->dock_time_s = 0.0;
  return true;
}

// The plant is the model: the executed trajectory is the governor's own prediction with t_back
// held between updates, bit for bit.
MissionResult RunNominal(const governor::ClosedLoopModel& model,
                         governor::ShiftGovernor* gov,
                         const State& deputy0,
                         const MissionOptions& options,
                         const constraints::ConstraintSet& cs) {
  const double dt = model.dt_s();
  const long total = static_cast<long>(std::ceil(options.duration_periods * model.period_s() / dt));
  MissionResult r;
  r.initial_deputy = deputy0;
  if (options.record_trajectory) r.trajectory.reserve(static_cast<std::size_t>(total));
  double t_back = 0.0;
  if (HardContact(cs, 0.0, model.ChiefAt(0), deputy0, &r))
    return StoppedAtStart(model.ChiefAt(0), deputy0, &r);
  if (!StartGovernor(gov, 0, deputy0, dt, &r, &t_back)) return r;

  double time_sum = 0.0;
  State x = deputy0;
  for (long k = 0; k < total; ++k) {
    if (!x.allFinite()) {  // never command thrust from a NaN or infinite state
      r.status = MissionStatus::kNonFinite;
      r.message = "deputy state is not finite at t = " + std::to_string(model.TimeOfStep(k)) + " s";
      return r;
    }
    if (gov != nullptr && k > 0 && k % options.update_every_steps == 0 && !gov->finished()) {
      const governor::UpdateSummary u = gov->Update(k, x);
      t_back = u.t_back_s;
      RecordUpdate(u, k, model.TimeOfStep(k), dt, &r, &time_sum);
      if (t_back == 0.0 && !r.dock_time_s) r.dock_time_s = model.TimeOfStep(k);
    }
    const State chief = model.ChiefAt(k);
    State xv;
    const Vector3 u = model.Control(k, x, t_back, &xv);
    const constraints::ConstraintValues h = RecordStep(cs, model.TimeOfStep(k), chief, x, u, &r);
    HardContact(cs, model.TimeOfStep(k), chief, x, &r);
    RecordContact(cs, model.TimeOfStep(k), chief, x, &r);
    if (options.record_trajectory)
      r.trajectory.push_back({model.TimeOfStep(k), chief, x, xv, u, t_back, h});
    r.delta_v_km_s += u.norm() * dt;
    x = model.Propagate(x, u);
    r.steps = k + 1;
  }
  Conclude(cs, model.TimeOfStep(total), model.ChiefAt(total), x, options, time_sum, &r);
  return r;
}

// The fault plant (fault_plant.hpp) flown with the governor and controller on its navigation
// estimate in the model frame; the executed trajectory is the true one.
MissionResult RunFaulty(const governor::ClosedLoopModel& model,
                        governor::ShiftGovernor* gov,
                        const State& deputy0,
                        const MissionOptions& options,
                        const constraints::ConstraintSet& cs) {
  const double dt = model.dt_s();
  const long total = static_cast<long>(std::ceil(options.duration_periods * model.period_s() / dt));
  MissionResult r;
  r.initial_deputy = deputy0;
  if (options.record_trajectory) r.trajectory.reserve(static_cast<std::size_t>(total));
  FaultPlant plant(model, options.faults, deputy0, options.fault_seed, options.fault_stream);
  double t_back = 0.0;
  if (HardContact(cs, 0.0, plant.chief(), plant.deputy(), &r))
    return StoppedAtStart(plant.chief(), plant.deputy(), &r);
  const bool started =
      plant.compensates_delay()
          ? StartGovernor(gov, 1, model.Propagate(plant.estimate(), Vector3::Zero()), dt, &r,
                          &t_back)
          : StartGovernor(gov, 0, plant.estimate(), dt, &r, &t_back);
  if (!started) return r;

  double time_sum = 0.0;
  bool captured = false;
  auto stop = [&](const std::string& what, long k) {
    r.status = MissionStatus::kNonFinite;
    r.message = what + " is not finite at t = " + std::to_string(model.TimeOfStep(k)) + " s";
    r.reanchors = plant.reanchors();
    r.reanchor_time_s = plant.reanchor_time_s();
    r.reanchor_max_offset_steps = plant.reanchor_max_offset_steps();
    return r;
  };
  for (long k = 0; k < total; ++k) {
    if (!plant.deputy().allFinite() || !plant.chief().allFinite()) return stop("state", k);
    if (k > 0) plant.Sense(k);
    if (!plant.estimate().allFinite()) return stop("navigation estimate", k);
    const long m_cmd = plant.CommandStep(k);
    const State x_cmd = plant.CommandState(k);
    // The plant is not the model: the governor keeps checking its shift until capture, even at
    // t_back = 0 (finished() describes the model's trajectory, not this one).
    const bool needed = gov != nullptr && (gov->t_back_s() != 0.0 || !captured);
    if (needed && k > 0 && k % options.update_every_steps == 0) {
      const governor::UpdateSummary u = gov->Update(m_cmd, x_cmd);
      t_back = u.t_back_s;
      RecordUpdate(u, m_cmd, model.TimeOfStep(k), dt, &r, &time_sum);
      if (t_back == 0.0 && !r.dock_time_s) r.dock_time_s = model.TimeOfStep(k);
    }
    State xv_m;
    Vector3 u_cmd, u_act;
    plant.Actuate(m_cmd, model.Control(m_cmd, x_cmd, t_back, &xv_m), &u_cmd, &u_act);
    const State& xc = plant.chief();
    const State& xd = plant.deputy();
    // Capture: the first contact docks the vehicles; the free-flying loop that follows is not
    // judged by h1, h3 (what it would violate is counted apart).
    if (!captured && !HardContact(cs, model.TimeOfStep(k), xc, xd, &r))
      captured = RecordContact(cs, model.TimeOfStep(k), xc, xd, &r);
    const constraints::ConstraintValues h =
        RecordStep(cs, model.TimeOfStep(k), xc, xd, u_cmd, &r, captured);
    if (options.record_trajectory)
      r.trajectory.push_back(
          {model.TimeOfStep(k), xc, xd, plant.ToTrueFrame(m_cmd, xv_m), u_act, t_back, h});
    r.delta_v_km_s += u_act.norm() * dt;
    plant.Advance(u_cmd, u_act);
    r.steps = k + 1;
  }
  r.reanchors = plant.reanchors();
  r.reanchor_time_s = plant.reanchor_time_s();
  r.reanchor_max_offset_steps = plant.reanchor_max_offset_steps();
  Conclude(cs, model.TimeOfStep(total), plant.chief(), plant.deputy(), options, time_sum, &r,
           captured);
  return r;
}

// A thrust guidance on the nominal plant: it plans every period_steps(), the plan's first input
// is held in between, and the executed trajectory is judged like a governor's. There is no
// shift: t_back is 0 and the virtual target is the Chief throughout.
MissionResult RunGuided(const governor::ClosedLoopModel& model,
                        ThrustGuidance& guidance,
                        const State& deputy0,
                        const MissionOptions& options,
                        const constraints::ConstraintSet& cs) {
  const double dt = model.dt_s();
  const long total = static_cast<long>(std::ceil(options.duration_periods * model.period_s() / dt));
  MissionResult r;
  r.initial_deputy = deputy0;
  if (options.record_trajectory) r.trajectory.reserve(static_cast<std::size_t>(total));
  if (HardContact(cs, 0.0, model.ChiefAt(0), deputy0, &r))
    return StoppedAtStart(model.ChiefAt(0), deputy0, &r);
  const int every = guidance.period_steps();
  LTSG_CHECK_ARG(every >= 1, "guidance update period must be >= 1 control step");
  r.plans.reserve(static_cast<std::size_t>(total / every + 1));
  double time_sum = 0.0;
  State x = deputy0;
  Vector3 u = Vector3::Zero();
  for (long k = 0; k < total; ++k) {
    if (!x.allFinite()) {
      r.status = MissionStatus::kNonFinite;
      r.message = "deputy state is not finite at t = " + std::to_string(model.TimeOfStep(k)) + " s";
      return r;
    }
    if (k % every == 0) {
      const GuidanceUpdate g = guidance.Update(k, x);
      u = g.u_km_s2;
      RecordPlan(g, model.TimeOfStep(k), &r, &time_sum);
    }
    const State chief = model.ChiefAt(k);
    const constraints::ConstraintValues h = RecordStep(cs, model.TimeOfStep(k), chief, x, u, &r);
    HardContact(cs, model.TimeOfStep(k), chief, x, &r);
    RecordContact(cs, model.TimeOfStep(k), chief, x, &r);
    if (options.record_trajectory)
      r.trajectory.push_back({model.TimeOfStep(k), chief, x, chief, u, 0.0, h});
    r.delta_v_km_s += u.norm() * dt;
    x = model.Propagate(x, u);
    r.steps = k + 1;
  }
  Conclude(cs, model.TimeOfStep(total), model.ChiefAt(total), x, options, time_sum, &r, false,
           true);
  return r;
}

}  // namespace

MissionResult RunMission(const governor::ClosedLoopModel& model,
                         ThrustGuidance& guidance,
                         const State& deputy0,
                         const MissionOptions& options) {
  options.Validate();
  if (options.faults.PlantFaulty())
    throw std::invalid_argument(
        "a thrust guidance flies the nominal plant only: [faults] that change the plant are not "
        "supported (docs/peers.md)");
  const constraints::ConstraintSet judge =
      options.judge_constraints ? constraints::ConstraintSet(*options.judge_constraints)
                                : model.constraints();
  return RunGuided(model, guidance, deputy0, options, judge);
}

MissionResult RunMission(const governor::ClosedLoopModel& model,
                         governor::ShiftGovernor* gov,
                         const State& deputy0,
                         const MissionOptions& options) {
  options.Validate();
  const constraints::ConstraintSet judge =
      options.judge_constraints ? constraints::ConstraintSet(*options.judge_constraints)
                                : model.constraints();
  if (options.faults.PlantFaulty()) return RunFaulty(model, gov, deputy0, options, judge);
  return RunNominal(model, gov, deputy0, options, judge);
}

}  // namespace ltsg::sim
