// SPDX-License-Identifier: MIT
// Input features of the time-shift predictor (SPEC §6, §8) and the phase models of the
// phase-adaptive sliding window (PA-SW): which model is used when, with which window.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ltsg/common/types.hpp"

namespace ltsg::learn {

/// Feature sets. kRawEci is the paper's [X_c, X_d] (dim 12, ECI, km and km/s). kPhysics is the
/// Deputy's state relative to the Chief in VNB axes (6), the Chief's orbital phase as
/// sin/cos(2 pi t / P) (2) and the shift in force divided by the period (1), dim 9. kOrbit is
/// scaled by the Chief's own orbit, computed from its state, so that one model flies a family of
/// orbits (docs/learning.md, "One model for a family of orbits"): the relative position in VNB,
/// km (3), the relative velocity in VNB divided by the mean motion n, km (3), sin/cos of the
/// Chief's true anomaly (2), the shift in force over the period (1), ln(P / 1 h) (1) and the
/// eccentricity (1), dim 11; its labels are in periods (OrbitScale).
enum class FeatureSet : std::uint8_t { kRawEci, kPhysics, kOrbit };

inline constexpr int kMaxFeatures = 12;

const char* ToString(FeatureSet f);
/// Parses "raw_eci", "physics" or "orbit"; returns false for anything else.
bool ParseFeatureSet(std::string_view name, FeatureSet* out);
int FeatureCount(FeatureSet f);
/// Names in order, with units (what model.json records).
std::vector<std::string> FeatureNames(FeatureSet f);

/// Writes FeatureCount(f) features of one sample to out and returns the sample's LabelUnit, s
/// (the orbit is read off the Chief's state once for both). `t_back_prev_s` is the shift in
/// force before the update (-period at the first one), `period_s` the Chief period (kRawEci,
/// kPhysics), `mu_km3_s2` the central body's (kOrbit: the orbit comes from the Chief's state).
double ComputeFeatures(FeatureSet f,
                       double time_s,
                       const State& chief_eci,
                       const State& deputy_eci,
                       double t_back_prev_s,
                       double period_s,
                       double* out,
                       double mu_km3_s2 = 0.0);

/// The unit a model of feature set `f` learns its labels in, s: the Chief period of its state for
/// kOrbit (so that a shift is a fraction of the orbit), 1 s otherwise.
double LabelUnit(FeatureSet f, const State& chief_eci, double mu_km3_s2);

/// When a phase model is used (PA-SW).
enum class PhaseKind : std::uint8_t {
  kInitial,  ///< at the first update only (t = 0)
  kFar,      ///< later updates with |p_rel| > near_distance_km
  kNear,     ///< later updates with |p_rel| <= near_distance_km
};
const char* ToString(PhaseKind k);
bool ParsePhaseKind(std::string_view name, PhaseKind* out);

/// One phase model of a scenario: kind and window (number of past samples, current included).
struct PhaseSpec {
  PhaseKind kind = PhaseKind::kFar;
  int window = 1;
};

/// The scenario's PA-SW layout (scenario keys learning.*).
struct PhaseLayout {
  std::vector<PhaseSpec> phases;  ///< at most one of each kind
  double near_distance_km = 1.0;
  /// Returns the index of the phase for an update (first = t = 0), or -1 when none applies.
  int Select(bool first, double distance_km) const;
};

}  // namespace ltsg::learn
