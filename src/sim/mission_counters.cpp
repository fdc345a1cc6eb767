// SPDX-License-Identifier: MIT
#include "ltsg/sim/mission_counters.hpp"

#include <algorithm>
#include <array>

namespace ltsg::sim {
namespace {

using M = MissionCounters;
constexpr Combine kSum = Combine::kSum;
constexpr Combine kMax = Combine::kMax;

constexpr std::array kFields = {
    CounterField{"violations", &M::violations, kSum, false},
    CounterField{"post_capture_violations", &M::post_capture_violations, kSum, true},
    CounterField{"active_updates", &M::active_updates, kSum, false},
    CounterField{"maintenance_updates", &M::maintenance_updates, kSum, false},
    CounterField{"bisection_updates", &M::bisection_updates, kSum, false},
    CounterField{"recovered_updates", &M::recovered_updates, kSum, false},
    CounterField{"unverified_updates", &M::unverified_updates, kSum, false},
    CounterField{"budget_limited_updates", &M::budget_limited_updates, kSum, false},
    CounterField{"predictions", &M::predictions, kSum, false},
    CounterField{"prediction_steps", &M::prediction_steps, kSum, false},
    CounterField{"accepted_predictions", &M::accepted_predictions, kSum, false},
    CounterField{"accepted_steps", &M::accepted_steps, kSum, false},
    CounterField{"certified_predictions", &M::certified_predictions, kSum, false},
    CounterField{"accepted_saturated_steps", &M::accepted_saturated_steps, kSum, false},
    CounterField{"rejected_steps", &M::rejected_steps, kSum, false},
    CounterField{"extension_steps", &M::extension_steps, kSum, false},
    CounterField{"learned_verified", &M::learned_verified, kSum, false},
    CounterField{"learned_rejected", &M::learned_rejected, kSum, false},
    CounterField{"learned_unchanged", &M::learned_unchanged, kSum, false},
    CounterField{"learned_held", &M::learned_held, kSum, false},
    CounterField{"extrapolated_verified", &M::extrapolated_verified, kSum, true},
    CounterField{"extrapolated_rejected", &M::extrapolated_rejected, kSum, true},
    CounterField{"lane_closer_verified", &M::lane_closer_verified, kSum, true},
    CounterField{"lane_farther_verified", &M::lane_farther_verified, kSum, true},
    CounterField{"ladder_verified", &M::ladder_verified, kSum, true},
    CounterField{"ladder_rejected", &M::ladder_rejected, kSum, true},
    CounterField{"update_steps_max", &M::update_steps_max, kMax, false},
    CounterField{"lp_solves", &M::lp_solves, kSum, true},
    CounterField{"lp_iterations", &M::lp_iterations, kSum, true},
    CounterField{"lp_iterations_max", &M::lp_iterations_max, kMax, true},
    CounterField{"lp_infeasible", &M::lp_infeasible, kSum, true},
    CounterField{"lp_iteration_limit", &M::lp_iteration_limit, kSum, true},
    CounterField{"lp_failed", &M::lp_failed, kSum, true},
    CounterField{"lp_relaxed", &M::lp_relaxed, kSum, true},
    CounterField{"plan_fallbacks", &M::plan_fallbacks, kSum, true},
    CounterField{"outside_linearization", &M::outside_linearization, kSum, true},
};

}  // namespace

MissionCounters& MissionCounters::operator+=(const MissionCounters& other) {
  for (const CounterField& f : kFields) {
    long& mine = this->*f.member;
    const long theirs = other.*f.member;
    mine = f.combine == Combine::kSum ? mine + theirs : std::max(mine, theirs);
  }
  return *this;
}

std::span<const CounterField> CounterFields() { return kFields; }

}  // namespace ltsg::sim
