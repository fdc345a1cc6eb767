// SPDX-License-Identifier: MIT
// The outcome of a mission (SPEC §5): what it achieved, its counters and its timings, as one
// struct described by one table. summary.json, run records, runs.csv, the results.h5 /runs table
// and the Python dicts all iterate OutcomeFields(): a new outcome field is one member, one row
// of the table (mission_outcome.cpp) and the code that computes it.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "ltsg/sim/mission_counters.hpp"

namespace ltsg::sim {

enum class MissionStatus {
  kSuccess,
  kInfeasibleStart,  ///< no feasible initial shift
  kNotDocked,        ///< t_back never reached 0 (thrust guidance: no contact), or the end
                     ///< state is outside the thresholds
  kViolation,        ///< a constraint was violated on the executed trajectory
  kNonFinite,        ///< the state became NaN or infinite; the mission was stopped
  kHardContact,      ///< contact faster than the soft-docking bound: a collision, not a docking
};
const char* ToString(MissionStatus s);
/// The status named by ToString, or nullopt.
std::optional<MissionStatus> ParseMissionStatus(std::string_view name);

struct MissionOutcome : MissionCounters {
  MissionStatus status = MissionStatus::kNotDocked;
  std::string message;
  bool success = false;
  /// Maxima over evaluated steps (NaN-free); empty if no step was evaluated.
  std::optional<double> max_h1;
  std::optional<double> max_h2_km_s2;
  std::optional<double> max_h3_km_s;
  double delta_v_km_s = 0.0;          ///< sum |u_k| dt
  std::optional<double> dock_time_s;  ///< first time t_back = 0 (shift governors only)
  /// First soft contact (ConstraintSet::SoftContact): inside r_contact at up to the contact
  /// speed. Empty for a run that never makes contact.
  std::optional<double> contact_time_s;
  double t_back_initial_s = 0.0;
  double final_distance_km = 0.0;
  double final_rel_speed_km_s = 0.0;
  /// The first update (or docked start) flagged "no verified shift" (UpdateSummary::unverified):
  /// its time, and the time of the violation it predicted (when known). The runtime-assurance
  /// status, apart from the outcome: flagged() or verified throughout.
  std::optional<double> first_unverified_time_s;
  std::optional<double> predicted_violation_time_s;
  /// The first planning update of a thrust guidance that flew its fallback (a failed solve).
  std::optional<double> first_fallback_time_s;
  /// Time of the first executed step that violated a constraint.
  std::optional<double> first_violation_time_s;
  /// The first contact faster than the soft-docking bound (ConstraintSet::SoftContact): its time
  /// and relative speed, km/s. The mission is then a failure, status kHardContact.
  std::optional<double> hard_contact_time_s;
  double hard_contact_speed_km_s = 0.0;
  long steps = 0;  ///< control steps flown
  // Wall clock, sums and extremes over active updates: not reproducible, never in an identity.
  double update_time_sum_s = 0.0;
  double update_time_mean_s = 0.0;
  double update_time_max_s = 0.0;
  double inference_time_sum_s = 0.0;     ///< hybrid: in the predictor
  double verification_time_sum_s = 0.0;  ///< hybrid: verifying predicted shifts
  double bisection_time_sum_s = 0.0;     ///< in bisections (every update of "tsg")

  bool flagged() const { return unverified_updates > 0; }
  double bisections_avoided() const {
    return active_updates == 0
               ? 0.0
               : 1.0 - static_cast<double>(bisection_updates) / static_cast<double>(active_updates);
  }
};

/// The files an outcome field goes to (a bit set).
enum OutcomeSink : unsigned {
  kInRecord = 1u,   ///< run records, results.h5 /runs and, unless wall clock, results_sha256
  kInRunsCsv = 2u,  ///< runs.csv
  kInSummary = 4u,  ///< a mission's summary.json (and Python's Mission.summary)
  kEverywhere = kInRecord | kInRunsCsv | kInSummary,
};

/// A member of MissionOutcome, by type: real, optional real (null when absent), counter,
/// flag, text, status (its ToString name).
using OutcomeMember = std::variant<double MissionOutcome::*,
                                   std::optional<double> MissionOutcome::*,
                                   long MissionOutcome::*,
                                   bool MissionOutcome::*,
                                   std::string MissionOutcome::*,
                                   MissionStatus MissionOutcome::*>;

/// One outcome field as every file names it.
struct OutcomeField {
  std::string_view name;  ///< JSON key, CSV column, HDF5 member
  std::string_view unit;  ///< "km", "km/s", "s", "1" (dimensionless), "" (not a quantity)
  OutcomeMember member;
  unsigned sinks;               ///< OutcomeSink bits
  bool wall_clock;              ///< a timing: written after the deterministic fields
  const CounterField* counter;  ///< the counter's row (mission_counters.hpp), or null
  std::string_view description;
};

/// Every outcome field in file order: the deterministic fields (counters in CounterFields()
/// order), then the wall-clock ones. Record writers put the run's identity before them and its
/// trajectory hash between the two groups.
std::span<const OutcomeField> OutcomeFields();

/// The field named `name`, or null.
const OutcomeField* FindOutcomeField(std::string_view name);

}  // namespace ltsg::sim
