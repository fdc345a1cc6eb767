// SPDX-License-Identifier: MIT
#include "ltsg/sim/mission_outcome.hpp"

#include <vector>

namespace ltsg::sim {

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
    case MissionStatus::kHardContact:
      return "hard_contact";
  }
  return "unknown";
}

std::optional<MissionStatus> ParseMissionStatus(std::string_view name) {
  for (MissionStatus s :
       {MissionStatus::kSuccess, MissionStatus::kInfeasibleStart, MissionStatus::kNotDocked,
        MissionStatus::kViolation, MissionStatus::kNonFinite, MissionStatus::kHardContact})
    if (name == ToString(s)) return s;
  return std::nullopt;
}

namespace {

using O = MissionOutcome;
constexpr unsigned kAll = kEverywhere;
constexpr unsigned kRecordOnly = kInRecord;
constexpr unsigned kSummaryOnly = kInSummary;

OutcomeField Field(std::string_view name,
                   std::string_view unit,
                   OutcomeMember member,
                   unsigned sinks,
                   std::string_view description,
                   bool wall_clock = false) {
  return {name, unit, member, sinks, wall_clock, nullptr, description};
}

std::vector<OutcomeField> MakeFields() {
  std::vector<OutcomeField> f = {
      Field("status", "", &O::status, kAll,
            "success, infeasible_start, not_docked, violation, non_finite or hard_contact"),
      Field("message", "", &O::message, kInRecord | kInSummary, "what happened, in words"),
      Field("success", "", &O::success, kAll, "docked within the thresholds, no violation"),
      Field("max_h1", "1", &O::max_h1, kAll, "largest line-of-sight cone value (<= 0 satisfied)"),
      Field("max_h2_km_s2", "km/s^2", &O::max_h2_km_s2, kAll, "largest thrust constraint value"),
      Field("max_h3_km_s", "km/s", &O::max_h3_km_s, kAll, "largest soft-docking value"),
      Field("delta_v_km_s", "km/s", &O::delta_v_km_s, kAll, "sum of |u| dt over the mission"),
      Field("dock_time_s", "s", &O::dock_time_s, kAll, "first time t_back = 0 (shift governors)"),
      Field("contact_time_s", "s", &O::contact_time_s, kAll,
            "first contact inside r_contact at up to the contact speed"),
      Field("t_back_initial_s", "s", &O::t_back_initial_s, kAll, "initial time shift"),
      Field("final_distance_km", "km", &O::final_distance_km, kAll, "Deputy to Chief at the end"),
      Field("final_rel_speed_km_s", "km/s", &O::final_rel_speed_km_s, kAll,
            "Deputy relative to Chief at the end"),
  };
  for (const CounterField& c : CounterFields()) {
    OutcomeField row = Field(c.name, "", static_cast<long O::*>(c.member), kAll, "counter");
    row.counter = &c;
    f.push_back(row);
  }
  const std::vector<OutcomeField> rest = {
      Field("first_unverified_time_s", "s", &O::first_unverified_time_s, kSummaryOnly,
            "first update flagged no verified shift"),
      Field("predicted_violation_time_s", "s", &O::predicted_violation_time_s, kSummaryOnly,
            "the violation that flagged update predicted"),
      Field("first_fallback_time_s", "s", &O::first_fallback_time_s, kSummaryOnly,
            "first plan update that flew the fallback thrust"),
      Field("first_violation_time_s", "s", &O::first_violation_time_s, kSummaryOnly,
            "first executed step with a violation"),
      Field("hard_contact_time_s", "s", &O::hard_contact_time_s, kSummaryOnly,
            "first contact faster than the soft-docking bound"),
      Field("hard_contact_speed_km_s", "km/s", &O::hard_contact_speed_km_s, kSummaryOnly,
            "relative speed of that contact"),
      Field("steps", "", &O::steps, kSummaryOnly, "control steps flown"),
      Field("update_time_sum_s", "s", &O::update_time_sum_s, kRecordOnly,
            "wall time of the active updates, summed", true),
      Field("update_time_mean_s", "s", &O::update_time_mean_s, kAll,
            "mean wall time of an active update", true),
      Field("update_time_max_s", "s", &O::update_time_max_s, kAll,
            "worst wall time of an active update", true),
      Field("inference_time_sum_s", "s", &O::inference_time_sum_s, kRecordOnly,
            "hybrid: wall time in the predictor", true),
      Field("verification_time_sum_s", "s", &O::verification_time_sum_s, kRecordOnly,
            "hybrid: wall time verifying predicted shifts", true),
      Field("bisection_time_sum_s", "s", &O::bisection_time_sum_s, kRecordOnly,
            "wall time in bisections", true),
  };
  f.insert(f.end(), rest.begin(), rest.end());
  return f;
}

}  // namespace

std::span<const OutcomeField> OutcomeFields() {
  static const std::vector<OutcomeField> fields = MakeFields();
  return fields;
}

const OutcomeField* FindOutcomeField(std::string_view name) {
  for (const OutcomeField& f : OutcomeFields())
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace ltsg::sim
