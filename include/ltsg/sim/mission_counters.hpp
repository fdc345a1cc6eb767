// SPDX-License-Identifier: MIT
// The counters of a mission (SPEC §5), counted in RunMission, summed over the runs of a
// campaign, and written and read by one table: summary.json, run records, campaign summaries
// and the report all iterate CounterFields(). A new counter is one member, one row of the
// table (mission_counters.cpp) and the code that counts it.
#pragma once

#include <cstdint>
#include <span>

namespace ltsg::sim {

struct MissionCounters {
  long violations = 0;               ///< executed control steps with any violation
  long post_capture_violations = 0;  ///< fault plant: steps after capture violating h1 or h3
  /// Updates that started or ended off t_back = 0 (the active phase; a back-off from 0 makes
  /// the governor active again).
  long active_updates = 0;
  long maintenance_updates = 0;  ///< updates at t_back = 0 that only extended its verification
  long bisection_updates = 0;
  long recovered_updates = 0;       ///< updates that backed off: the held shift failed
  long unverified_updates = 0;      ///< updates flagged "no verified shift" (SPEC §5)
  long budget_limited_updates = 0;  ///< updates whose prediction budget ran out
  long predictions = 0;             ///< closed-loop predictions over active updates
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
  long lane_closer_verified = 0;   ///< hybrid lanes: flown candidate closer to 0 than proposed
  long lane_farther_verified = 0;  ///< hybrid lanes: flown candidate farther from 0 than proposed
  long ladder_verified = 0;        ///< hybrid lanes: ladder shifts verified and used
  long ladder_rejected = 0;        ///< hybrid lanes: ladders where no shift verified
  long update_steps_max = 0;       ///< largest steps + extension_steps of an active update
  // Thrust guidance (thrust_guidance.hpp, the MPC peer): its planning updates.
  long lp_solves = 0;              ///< planning updates (one LP each)
  long lp_iterations = 0;          ///< simplex iterations, summed
  long lp_iterations_max = 0;      ///< of the worst update
  long lp_infeasible = 0;          ///< LPs proven infeasible
  long lp_iteration_limit = 0;     ///< LPs stopped at the iteration limit
  long lp_failed = 0;              ///< LPs abandoned by the solver (numerical trouble)
  long lp_relaxed = 0;             ///< infeasible plans replaced by the relaxed plan
  long plan_fallbacks = 0;         ///< updates that flew the fallback thrust instead of a plan
  long outside_linearization = 0;  ///< updates from a state outside the linear model's range

  /// Adds another mission's (or update's) counters: sums, and the largest of the maxima.
  MissionCounters& operator+=(const MissionCounters& other);
  bool operator==(const MissionCounters&) const = default;
};

enum class Combine : std::uint8_t { kSum, kMax };

/// One counter as every file names it.
struct CounterField {
  const char* name;  ///< JSON key and CSV column
  long MissionCounters::*member;
  Combine combine;
  bool omit_when_zero;  ///< absent from records when 0 (counters of options rarely set)
};

/// Every counter, in file order.
std::span<const CounterField> CounterFields();

}  // namespace ltsg::sim
