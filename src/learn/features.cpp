// SPDX-License-Identifier: MIT
#include "ltsg/learn/features.hpp"

#include <cmath>
#include <numbers>

#include "ltsg/astro/frames.hpp"
#include "ltsg/astro/orbital_elements.hpp"

namespace ltsg::learn {

const char* ToString(FeatureSet f) {
  switch (f) {
    case FeatureSet::kRawEci:
      return "raw_eci";
    case FeatureSet::kPhysics:
      return "physics";
    case FeatureSet::kOrbit:
      return "orbit";
  }
  return "?";
}

bool ParseFeatureSet(std::string_view name, FeatureSet* out) {
  if (name == "raw_eci")
    *out = FeatureSet::kRawEci;
  else if (name == "physics")
    *out = FeatureSet::kPhysics;
  else if (name == "orbit")
    *out = FeatureSet::kOrbit;
  else
    return false;
  return true;
}

int FeatureCount(FeatureSet f) {
  return f == FeatureSet::kRawEci ? 12 : f == FeatureSet::kPhysics ? 9 : 11;
}

std::vector<std::string> FeatureNames(FeatureSet f) {
  if (f == FeatureSet::kRawEci)
    return {"chief_x_km",    "chief_y_km",     "chief_z_km",     "chief_vx_km_s",
            "chief_vy_km_s", "chief_vz_km_s",  "deputy_x_km",    "deputy_y_km",
            "deputy_z_km",   "deputy_vx_km_s", "deputy_vy_km_s", "deputy_vz_km_s"};
  if (f == FeatureSet::kOrbit)
    return {"rel_v_km",           "rel_n_km",         "rel_b_km",
            "rel_vv_over_n_km",   "rel_vn_over_n_km", "rel_vb_over_n_km",
            "sin_true_anomaly",   "cos_true_anomaly", "t_back_prev_over_period",
            "log_period_over_1h", "eccentricity"};
  return {"rel_v_km",    "rel_n_km",    "rel_b_km",
          "rel_vv_km_s", "rel_vn_km_s", "rel_vb_km_s",
          "sin_phase",   "cos_phase",   "t_back_prev_over_period"};
}

double LabelUnit(FeatureSet f, const State& chief_eci, double mu_km3_s2) {
  if (f != FeatureSet::kOrbit) return 1.0;
  return astro::OrbitalPeriod(astro::StateToElements(chief_eci, mu_km3_s2).a_km, mu_km3_s2);
}

double ComputeFeatures(FeatureSet f,
                       double time_s,
                       const State& chief_eci,
                       const State& deputy_eci,
                       double t_back_prev_s,
                       double period_s,
                       double* out,
                       double mu_km3_s2) {
  if (f == FeatureSet::kRawEci) {
    for (int i = 0; i < 6; ++i) out[i] = chief_eci[i];
    for (int i = 0; i < 6; ++i) out[6 + i] = deputy_eci[i];
    return 1.0;
  }
  const State rel = astro::RelativeStateVnb(chief_eci, deputy_eci);
  if (f == FeatureSet::kOrbit) {
    const astro::OrbitalElements e = astro::StateToElements(chief_eci, mu_km3_s2);
    const double period = astro::OrbitalPeriod(e.a_km, mu_km3_s2);
    const double n = 2.0 * std::numbers::pi / period;  // rad/s
    for (int i = 0; i < 3; ++i) out[i] = rel[i];
    for (int i = 3; i < 6; ++i) out[i] = rel[i] / n;
    out[6] = std::sin(e.nu_rad);
    out[7] = std::cos(e.nu_rad);
    out[8] = t_back_prev_s / period;
    out[9] = std::log(period / 3600.0);
    out[10] = e.e;
    return period;
  }
  for (int i = 0; i < 6; ++i) out[i] = rel[i];
  const double phase = 2.0 * std::numbers::pi * std::fmod(time_s, period_s) / period_s;
  out[6] = std::sin(phase);
  out[7] = std::cos(phase);
  out[8] = t_back_prev_s / period_s;
  return 1.0;
}

const char* ToString(PhaseKind k) {
  switch (k) {
    case PhaseKind::kInitial:
      return "initial";
    case PhaseKind::kFar:
      return "far";
    case PhaseKind::kNear:
      return "near";
  }
  return "?";
}

bool ParsePhaseKind(std::string_view name, PhaseKind* out) {
  if (name == "initial")
    *out = PhaseKind::kInitial;
  else if (name == "far")
    *out = PhaseKind::kFar;
  else if (name == "near")
    *out = PhaseKind::kNear;
  else
    return false;
  return true;
}

int PhaseLayout::Select(bool first, double distance_km) const {
  const PhaseKind want = first                            ? PhaseKind::kInitial
                         : distance_km > near_distance_km ? PhaseKind::kFar
                                                          : PhaseKind::kNear;
  for (std::size_t i = 0; i < phases.size(); ++i)
    if (phases[i].kind == want) return static_cast<int>(i);
  // Without an initial model the first update uses the far/near model (its window permitting).
  if (first) return Select(false, distance_km);
  return -1;
}

}  // namespace ltsg::learn
