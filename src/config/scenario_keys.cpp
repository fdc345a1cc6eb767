// SPDX-License-Identifier: MIT
// The scenario key table (README "Scenario file format", `ltsg keys`): each key's type, check,
// description and binding to a Scenario member, whose initializer is the key's default.
#include <fmt/format.h>

#include <algorithm>
#include <numbers>
#include <stdexcept>

#include "config/scenario_internal.hpp"
#include "ltsg/astro/epoch.hpp"

namespace ltsg::config {
namespace internal {
namespace {

void Assign(double& x, const Value& v) { x = std::get<double>(v); }
void Assign(int& x, const Value& v) { x = static_cast<int>(std::get<std::int64_t>(v)); }
void Assign(long& x, const Value& v) { x = static_cast<long>(std::get<std::int64_t>(v)); }
void Assign(bool& x, const Value& v) { x = std::get<bool>(v); }
void Assign(std::string& x, const Value& v) { x = std::get<std::string>(v); }
template <int N>
void Assign(Eigen::Matrix<double, N, 1>& x, const Value& v) {
  const auto& a = std::get<std::vector<double>>(v);  // the size is checked on reading
  for (int k = 0; k < N; ++k) x[k] = a[static_cast<std::size_t>(k)];
}
Value AsValue(double x) { return x; }
Value AsValue(int x) { return std::int64_t{x}; }
Value AsValue(long x) { return std::int64_t{x}; }
Value AsValue(bool x) { return Value(std::in_place_type<bool>, x); }
Value AsValue(const std::string& x) { return x; }
template <int N>
Value AsValue(const Eigen::Matrix<double, N, 1>& x) {
  return std::vector<double>(x.data(), x.data() + N);
}

// A key bound to one member: `field` maps a (const) Scenario to the member.
template <typename Field>
Binding To(Field field) {
  return {[field](Scenario& s, const Value& v) { Assign(field(s), v); },
          [field](const Scenario& s) { return AsValue(field(s)); }};
}
// A key in degrees bound to a member in radians.
template <typename Field>
Binding Degrees(Field field) {
  return {[field](Scenario& s, const Value& v) {
            field(s) = std::get<double>(v) * std::numbers::pi / 180.0;
          },
          [field](const Scenario& s) { return Value(field(s) * 180.0 / std::numbers::pi); }};
}
// A VNB sigma key: the vector, and the dispersion drawn in VNB.
template <typename Field>
Binding VnbSigma(Field field) {
  return {[field](Scenario& s, const Value& v) {
            Assign(field(s), v);
            s.dispersion.in_vnb = true;
          },
          [field](const Scenario& s) { return AsValue(field(s)); }};
}
Binding Approach() {
  return {[](Scenario& s, const Value& v) {
            s.closed_loop.constraints.approach = std::get<std::string>(v) == "+vbar"
                                                     ? constraints::ApproachSide::kPlusVbar
                                                     : constraints::ApproachSide::kMinusVbar;
          },
          [](const Scenario& s) {
            return Value(std::string(constraints::ToString(s.closed_loop.constraints.approach)));
          }};
}
Binding VerificationKey() {
  return {[](Scenario& s, const Value& v) {
            // "auto" (the default): a scenario always has its certificate, so certified.
            s.tsg.verification = std::get<std::string>(v) == "full"
                                     ? governor::Verification::kFull
                                     : governor::Verification::kCertified;
          },
          [](const Scenario& s) { return Value(std::string(ToString(s.tsg.verification))); }};
}
Binding PrecisionKey() {
  return {
      [](Scenario& s, const Value& v) {
        learn::ParsePrecision(std::get<std::string>(v), &s.inference.precision);
      },
      [](const Scenario& s) { return Value(std::string(learn::ToString(s.inference.precision))); }};
}

Check EpochCheck() {
  return [](const Value& v) -> std::string {
    const auto& text = std::get<std::string>(v);
    if (text.empty()) return "";
    try {
      astro::ParseEpoch(text);
    } catch (const std::invalid_argument& e) {  // "epoch "TEXT": why": the value is named
      const std::string why = e.what();
      const std::size_t colon = why.find("\": ");
      return colon == std::string::npos ? why : why.substr(colon + 3);
    }
    return "";
  };
}

}  // namespace

const std::vector<KeySpec>& Specs() {
  static const std::vector<KeySpec> specs = {
      {"scenario.name", Kind::kString, kRequired, NonEmpty(), "short name used in outputs",
       To([](auto& s) -> auto& { return s.name; })},
      {"scenario.description", Kind::kString, kOptional, Any(), "free text",
       To([](auto& s) -> auto& { return s.description; })},
      {"scenario.epoch",
       Kind::kString,
       kOptional,
       EpochCheck(),
       "calendar time of t = 0 with its scale, \"YYYY-MM-DDThh:mm:ss[.fff] UTC\" or \"... TDB\" "
       "(empty: none; needed for the CCSDS OEM files); changes no flight",
       {[](Scenario& s, const Value& v) {
          s.epoch = std::get<std::string>(v);
          if (!s.epoch.empty()) s.epoch_value = astro::ParseEpoch(s.epoch);
        },
        [](const Scenario& s) { return Value(s.epoch); }}},
      {"chief.a_km", Kind::kDouble, kRequired, Gt(0), "semi-major axis, km",
       To([](auto& s) -> auto& { return s.chief.a_km; })},
      {"chief.e", Kind::kDouble, kRequired, Closed(0.0, 0.99), "eccentricity",
       To([](auto& s) -> auto& { return s.chief.e; })},
      {"chief.i_rad", Kind::kDouble, kRequired, Closed(0.0, std::numbers::pi), "inclination, rad",
       To([](auto& s) -> auto& { return s.chief.i_rad; })},
      {"chief.raan_rad", Kind::kDouble, kRequired, Any(), "right ascension of the node, rad",
       To([](auto& s) -> auto& { return s.chief.raan_rad; })},
      {"chief.argp_rad", Kind::kDouble, kRequired, Any(), "argument of periapsis, rad",
       To([](auto& s) -> auto& { return s.chief.argp_rad; })},
      {"chief.nu0_rad", Kind::kDouble, kRequired, Any(), "true anomaly at t = 0, rad",
       To([](auto& s) -> auto& { return s.chief.nu_rad; })},
      {"chief.mu_km3_s2", Kind::kDouble, kOptional, Gt(0), "gravitational parameter, km^3/s^2",
       To([](auto& s) -> auto& { return s.closed_loop.mu_km3_s2; })},
      {"chief.body_radius_km", Kind::kDouble, kOptional, Gt(0),
       "radius of the central body (Earth's equatorial); the perigee must clear it, km",
       To([](auto& s) -> auto& { return s.body_radius_km; })},
      {"deputy.dr_eci_km", Kind::kVec3, kStart, Any(),
       "mean initial position relative to the Chief, ECI, km",
       To([](auto& s) -> auto& { return s.deputy_mean.dr_eci_km; })},
      {"deputy.dv_eci_km_s", Kind::kVec3, kStart, Any(),
       "mean initial velocity relative to the Chief, ECI, km/s",
       To([](auto& s) -> auto& { return s.deputy_mean.dv_eci_km_s; })},
      {"deputy.dr_vnb_km", Kind::kVec3, kStart, Any(),
       "or: mean initial position in the Chief's VNB frame (x along v, y along r x v, z = x "
       "cross y), km"},
      {"deputy.dv_vnb_km_s", Kind::kVec3, kStart, Any(),
       "with dr_vnb_km: mean initial velocity seen in the rotating VNB frame, km/s"},
      {"deputy.dr_lvlh_km", Kind::kVec3, kStart, Any(),
       "or: mean initial position in the Chief's LVLH (Hill) frame (x radial out, z along r x "
       "v, y = z cross x), km"},
      {"deputy.dv_lvlh_km_s", Kind::kVec3, kStart, Any(),
       "with dr_lvlh_km: mean initial velocity seen in the rotating LVLH frame, km/s"},
      {"deputy.elements.a_km", Kind::kDouble, kStart, Gt(0),
       "or: the Deputy's own osculating elements at t = 0: semi-major axis, km"},
      {"deputy.elements.e", Kind::kDouble, kStart, Closed(0.0, 0.99), "eccentricity"},
      {"deputy.elements.i_rad", Kind::kDouble, kStart, Closed(0.0, std::numbers::pi),
       "inclination, rad"},
      {"deputy.elements.raan_rad", Kind::kDouble, kStart, Any(),
       "right ascension of the node, rad"},
      {"deputy.elements.argp_rad", Kind::kDouble, kStart, Any(), "argument of periapsis, rad"},
      {"deputy.elements.nu0_rad", Kind::kDouble, kStart, Any(), "true anomaly at t = 0, rad"},
      {"deputy.u_max_km_s2", Kind::kDouble, kRequired, Gt(0), "thrust limit, km/s^2",
       To([](auto& s) -> auto& { return s.closed_loop.constraints.u_max_km_s2; })},
      {"controller.dt_s", Kind::kDouble, kRequired, Gt(0), "control period, s",
       To([](auto& s) -> auto& { return s.closed_loop.dt_s; })},
      {"controller.substeps", Kind::kInt, kOptional,
       IntIn(1, 10000, "a smaller dt_s is the way to more steps"), "RK4 steps per control period",
       To([](auto& s) -> auto& { return s.closed_loop.substeps; })},
      {"controller.q_diag", Kind::kVec6, kOptional, AllGe(0), "diagonal of Q",
       To([](auto& s) -> auto& { return s.closed_loop.gains.q_diag; })},
      {"controller.r_diag", Kind::kVec3, kOptional, AllGt(0), "diagonal of R",
       To([](auto& s) -> auto& { return s.closed_loop.gains.r_diag; })},
      {"controller.table_step_s", Kind::kDouble, kOptional, Gt(0),
       "largest node spacing of the Chief ephemeris and gain table, s",
       To([](auto& s) -> auto& { return s.closed_loop.table_step_s; })},
      {"constraints.approach", Kind::kString, kOptional, OneOf({"-vbar", "+vbar"}),
       "approach side; sets the docking axis", Approach()},
      {"constraints.cone_half_angle_deg", Kind::kDouble, kRequired, Open(0, 90),
       "LoS half-cone angle, deg",
       Degrees([](auto& s) -> auto& { return s.closed_loop.constraints.cone_half_angle_rad; })},
      {"constraints.g1_km", Kind::kDouble, kRequired, Gt(0), "soft docking active range, km",
       To([](auto& s) -> auto& { return s.closed_loop.constraints.g1_km; })},
      {"constraints.g2_1_s", Kind::kDouble, kRequired, Ge(0), "soft docking slope, 1/s",
       To([](auto& s) -> auto& { return s.closed_loop.constraints.g2_1_s; })},
      {"constraints.g3_km_s", Kind::kDouble, kRequired, Ge(0), "soft docking offset, km/s",
       To([](auto& s) -> auto& { return s.closed_loop.constraints.g3_km_s; })},
      {"constraints.r_contact_km", Kind::kDouble, kOptional, Ge(0), "contact radius, km",
       To([](auto& s) -> auto& { return s.closed_loop.constraints.r_contact_km; })},
      {"constraints.contact_speed_km_s", Kind::kDouble, kOptional, Gt(0),
       "largest relative speed at contact that docks; faster is a hard contact (a failure), km/s",
       To([](auto& s) -> auto& { return s.closed_loop.constraints.contact_speed_km_s; })},
      {"constraints.violation_tol", Kind::kDouble, kOptional, Ge(0),
       "constraint value counted as a violation",
       To([](auto& s) -> auto& { return s.closed_loop.constraints.violation_tol; })},
      {"governor.update_period_s", Kind::kDouble, kRequired, Gt(0),
       "TSG update period P_TSG, s (integer multiple of dt_s)",
       To([](auto& s) -> auto& { return s.update_period_s; })},
      {"governor.tolerance_s", Kind::kDouble, kOptional, Gt(0), "bisection tolerance, s",
       To([](auto& s) -> auto& { return s.tsg.tolerance_s; })},
      {"governor.max_iterations", Kind::kInt, kOptional,
       IntIn(1, 64, "64 halvings of half a period reach below any tolerance a double can resolve"),
       "bisection iterations per update",
       To([](auto& s) -> auto& { return s.tsg.max_iterations; })},
      {"governor.test_zero_first", Kind::kBool, kOptional, Any(), "try t_back = 0 first",
       To([](auto& s) -> auto& { return s.tsg.test_zero_first; })},
      {"governor.initial_search_step_s", Kind::kDouble, kOptional, Gt(0),
       "step of the initial-shift search away from 0, s",
       To([](auto& s) -> auto& { return s.tsg.initial_search_step_s; })},
      {"governor.verification", Kind::kString, kOptional, OneOf({"auto", "full", "certified"}),
       "auto (the library's default too): certified, since a scenario builds its certificate; "
       "full: simulate the whole horizon to accept; certified: accept early (same verdicts)",
       VerificationKey()},
      {"governor.certificate_check_every_steps", Kind::kInt, kOptional, IntIn(1, kIntMax),
       "test the terminal certificate every this many steps",
       To([](auto& s) -> auto& { return s.certificate.check_every_steps; })},
      {"governor.certificate_max_shift_s", Kind::kDouble, kOptional, Gt(0),
       "largest |t_back| covered by the certificate's shift table, s",
       To([](auto& s) -> auto& { return s.certificate.max_shift_s; })},
      {"governor.max_prediction_steps", Kind::kInt, kOptional, IntIn(0, std::int64_t{1} << 62),
       "control steps the predictions of one update may simulate (0: unlimited); when spent, "
       "the update keeps the best shift verified so far",
       To([](auto& s) -> auto& { return s.tsg.max_prediction_steps; })},
      {"mission.duration_periods", Kind::kDouble, kOptional, Gt(0), "mission length, Chief periods",
       To([](auto& s) -> auto& { return s.mission.duration_periods; })},
      {"mission.success_distance_km", Kind::kDouble, kOptional, Gt(0),
       "success: final distance at most this, km",
       To([](auto& s) -> auto& { return s.mission.success_distance_km; })},
      {"mission.success_speed_km_s", Kind::kDouble, kOptional, Gt(0),
       "success: final relative speed at most this, km/s",
       To([](auto& s) -> auto& { return s.mission.success_speed_km_s; })},
      {"dispersion.position_sigma_frac", Kind::kDouble, kOptional, Ge(0),
       "position sigma / |dr_mean|",
       To([](auto& s) -> auto& { return s.dispersion.position_sigma_frac; })},
      {"dispersion.velocity_sigma_frac", Kind::kDouble, kOptional, Ge(0),
       "velocity sigma / |dv_mean|",
       To([](auto& s) -> auto& { return s.dispersion.velocity_sigma_frac; })},
      {"dispersion.position_sigma_vnb_km", Kind::kVec3, kWhenGiven, AllGe(0),
       "or: position sigmas per axis of the Chief's rotating VNB frame, km (replaces the "
       "fractions; with velocity_sigma_vnb_km_s)",
       VnbSigma([](auto& s) -> auto& { return s.dispersion.position_sigma_vnb_km; })},
      {"dispersion.velocity_sigma_vnb_km_s", Kind::kVec3, kWhenGiven, AllGe(0),
       "velocity sigmas per VNB axis, as seen in the rotating frame, km/s",
       VnbSigma([](auto& s) -> auto& { return s.dispersion.velocity_sigma_vnb_km_s; })},
      {"dispersion.max_draws", Kind::kInt, kOptional,
       IntIn(1, 10000,
             "every draw runs the feasibility filter, about 40 ms in LEO: 10000 draws already "
             "take about 7 minutes of one run"),
       "draws allowed per run before giving up",
       To([](auto& s) -> auto& { return s.dispersion.max_draws; })},
      {"faults.j2", Kind::kBool, kOptional, Any(),
       "J2 in the plant; the governor keeps its two-body model",
       To([](auto& s) -> auto& { return s.mission.faults.j2; })},
      {"faults.nav_position_sigma_km", Kind::kDouble, kOptional, Ge(0),
       "navigation noise on the relative position, per axis, 1 sigma, km",
       To([](auto& s) -> auto& { return s.mission.faults.nav_position_sigma_km; })},
      {"faults.nav_velocity_sigma_km_s", Kind::kDouble, kOptional, Ge(0),
       "navigation noise on the relative velocity, per axis, 1 sigma, km/s",
       To([](auto& s) -> auto& { return s.mission.faults.nav_velocity_sigma_km_s; })},
      {"faults.nav_process_sigma_km_s2", Kind::kDouble, kOptional, Ge(0),
       "process noise tuning the navigation Kalman filter, km/s^2 (0: raw measurements)",
       To([](auto& s) -> auto& { return s.mission.faults.nav_process_sigma_km_s2; })},
      {"faults.thrust_scale", Kind::kDouble, kOptional, Closed(0.5, 1.5),
       "applied / commanded thrust magnitude",
       To([](auto& s) -> auto& { return s.mission.faults.thrust_scale; })},
      {"faults.thrust_scale_sigma", Kind::kDouble, kOptional, Closed(0.0, 0.1),
       "per-run spread of the thrust scale, 1 sigma",
       To([](auto& s) -> auto& { return s.mission.faults.thrust_scale_sigma; })},
      {"faults.thrust_misalignment_deg", Kind::kDouble, kOptional, Closed(0.0, 45.0),
       "thrust direction error, deg, fixed direction per run",
       To([](auto& s) -> auto& { return s.mission.faults.thrust_misalignment_deg; })},
      {"faults.actuation_delay_steps", Kind::kInt, kOptional, IntIn(0, 1),
       "control periods between a command and its application",
       To([](auto& s) -> auto& { return s.mission.faults.actuation_delay_steps; })},
      {"faults.delay_compensation", Kind::kBool, kOptional, Any(),
       "command for the state predicted one step ahead when there is a delay",
       To([](auto& s) -> auto& { return s.mission.faults.delay_compensation; })},
      {"faults.reanchor_every_s", Kind::kDouble, kOptional, Ge(0),
       "re-anchor the Chief model's phase on the measured Chief every this, s (0: never)",
       To([](auto& s) -> auto& { return s.mission.faults.reanchor_every_s; })},
      {"faults.tighten_cone_deg", Kind::kDouble, kOptional, Ge(0),
       "the governor verifies with a half-cone narrower by this, deg",
       To([](auto& s) -> auto& { return s.mission.faults.tighten_cone_deg; })},
      {"faults.tighten_g3_km_s", Kind::kDouble, kOptional, Ge(0),
       "the governor verifies with g3 lower by this, km/s",
       To([](auto& s) -> auto& { return s.mission.faults.tighten_g3_km_s; })},
      {"faults.tighten_position_km", Kind::kDouble, kOptional, Ge(0),
       "the governor keeps a ball of this radius in the cone and docks this far inside r_contact, "
       "km",
       To([](auto& s) -> auto& { return s.mission.faults.tighten_position_km; })},
      {"learning.models_dir", Kind::kString, kOptional, Any(),
       "model directory of --governor ltsg; empty: models/<scenario.name> beside scenarios/",
       To([](auto& s) -> auto& { return s.models_dir; })},
      {"learning.window_initial", Kind::kInt, Literal(0), IntIn(0, 100000),
       "window of the model used at t = 0 (0: no initial model)"},
      {"learning.window_far", Kind::kInt, Literal(1), IntIn(1, 100000),
       "window of the model used beyond near_distance_km of the Chief, samples"},
      {"learning.window_near", Kind::kInt, Literal(1), IntIn(1, 100000),
       "window of the model used within near_distance_km, samples"},
      {"learning.near_distance_km", Kind::kDouble, kOptional, Gt(0),
       "distance at which the near model takes over, km",
       To([](auto& s) -> auto& { return s.phases.near_distance_km; })},
      {"learning.hybrid_n1", Kind::kInt, kOptional, IntIn(1, kIntMax),
       "consecutive unchanged predictions before a bisection",
       To([](auto& s) -> auto& { return s.hybrid.n1; })},
      {"learning.hybrid_n2", Kind::kInt, kOptional, IntIn(1, kIntMax),
       "consecutive rejected predictions before a bisection",
       To([](auto& s) -> auto& { return s.hybrid.n2; })},
      {"learning.hybrid_eps_s", Kind::kDouble, kOptional, Ge(0),
       "a prediction within this of the held shift is unchanged, s",
       To([](auto& s) -> auto& { return s.hybrid.eps_s; })},
      {"learning.inference_precision", Kind::kString, kOptional, OneOf({"double", "single"}),
       "arithmetic of the LSTM at inference: double (LibTorch to 1e-12) or single (2x faster, "
       "~1e-7 of the output)",
       PrecisionKey()},
      {"learning.hybrid_extrapolate", Kind::kBool, kOptional, Any(),
       "when the network leaves the shift unchanged, verify its trend once (beyond the paper)",
       To([](auto& s) -> auto& { return s.hybrid.extrapolate; })},
      {"learning.outside_family", Kind::kString, kOptional, OneOf({"error", "warn"}),
       "a family model (docs/learning.md) on an orbit outside its family: refuse it, or fly it "
       "with a warning (every proposal is still verified)",
       To([](auto& s) -> auto& { return s.outside_family; })},
      {"learning.hybrid_lanes", Kind::kInt, kOptional, IntIn(1, 8),
       "candidates verified side by side: lane i of L at 2 i / L of the proposed change, and a "
       "ladder from the tolerance to 0 when the network gives no change (beyond the paper; 1: "
       "the proposal alone)",
       To([](auto& s) -> auto& { return s.hybrid.lanes; })},
      {"mpc.sample_s", Kind::kDouble, kOptional, Gt(0),
       "MPC plan step and re-solve period, s (a multiple of dt_s; the cone axis turns <= 2.5 "
       "deg per step on the shipped orbits)",
       To([](auto& s) -> auto& { return s.mpc.sample_s; })},
      {"mpc.horizon", Kind::kInt, kOptional, IntIn(2, 10000),
       "MPC plan steps (60 x 30 s covers the last 10 km at the speed bound)",
       To([](auto& s) -> auto& { return s.mpc.horizon; })},
      {"mpc.cone_faces", Kind::kInt, kOptional, IntIn(3, 64),
       "faces of the pyramid inscribed in the LoS cone",
       To([](auto& s) -> auto& { return s.mpc.cone_faces; })},
      {"mpc.cone_margin_deg", Kind::kDouble, kOptional, Closed(0.0, 89.0),
       "the pyramid is narrower than the cone by this, deg, and by the axis's turn per step",
       To([](auto& s) -> auto& { return s.mpc.cone_margin_deg; })},
      {"mpc.tracking_m_s_per_km", Kind::kDouble, kOptional, Ge(0),
       "price of distance along the docking axis, m/s of delta-V per km per plan step",
       To([](auto& s) -> auto& { return s.mpc.tracking_m_s_per_km; })},
      {"mpc.terminal_factor", Kind::kDouble, kOptional, Ge(1),
       "the last plan step's distance weighs this many times more",
       To([](auto& s) -> auto& { return s.mpc.terminal_factor; })},
      {"mpc.contact_speed_km_s", Kind::kDouble, kOptional, Gt(0),
       "approach bound |v_rel| <= this + speed_gain_1_s x distance along the axis, km/s",
       To([](auto& s) -> auto& { return s.mpc.contact_speed_km_s; })},
      {"mpc.speed_gain_1_s", Kind::kDouble, kOptional, Ge(0), "slope of the approach bound, 1/s",
       To([](auto& s) -> auto& { return s.mpc.speed_gain_1_s; })},
      {"mpc.relax_m_s_per_km", Kind::kDouble, kOptional, Ge(0),
       "an infeasible plan is re-solved with its cone rows priced at this, m/s per km (0: "
       "never; the update flies the fallback)",
       To([](auto& s) -> auto& { return s.mpc.relax_m_s_per_km; })},
      {"mpc.max_iterations", Kind::kInt, kOptional, IntIn(1, kIntMax),
       "simplex iterations per plan; beyond, the update flies the fallback thrust",
       To([](auto& s) -> auto& { return s.mpc.max_iterations; })},
      {"mpc.max_range_km", Kind::kDouble, kOptional, Gt(0),
       "farther from the Chief, km, updates are flagged outside the linearization",
       To([](auto& s) -> auto& { return s.mpc.max_range_km; })},
  };
  return specs;
}

// Keys that existed once, with why they went: a file that sets one gets the reason, not a guess.
const char* RetiredKeyReason(const std::string& path) {
  if (path == "faults.recover_held_shift")
    return "no longer a key: the governor always keeps a held shift verified one horizon ahead "
           "and backs off when it cannot (SPEC §5); remove the line";
  return nullptr;
}

bool IsRequired(const KeySpec& spec) { return spec.need.need == kRequired; }

// The default of an optional key: the default Scenario's value, or the literal of a key that
// Build assembles. Returned by value, never as an optional<Value> (GCC 12 warns wrongly
// about the variant's vector under the sanitizers).
Value DefaultValue(const KeySpec& spec) {
  if (spec.need.literal) return Value(*spec.need.literal);
  static const Scenario defaults{};
  return spec.bind.get(defaults);
}

namespace {

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string Suggestion(const std::string& path) {
  std::string best;
  std::size_t best_d = std::string::npos;
  const std::string leaf =
      path.substr(path.rfind('.') == std::string::npos ? 0 : path.rfind('.') + 1);
  for (const auto& s : Specs()) {
    const std::string p = s.path;
    const std::string pleaf = p.substr(p.rfind('.') + 1);
    const std::size_t d = std::min(EditDistance(path, p), EditDistance(leaf, pleaf) + 1);
    if (d < best_d) {
      best_d = d;
      best = p;
    }
  }
  if (best_d <= std::max<std::size_t>(3, path.size() / 3)) return "; did you mean '" + best + "'?";
  return "";
}

bool IsSection(const std::string& path) {
  for (const auto& s : Specs())
    if (std::string_view(s.path).starts_with(path + ".")) return true;
  return false;
}

bool IsVerificationKey(const std::string& path) {
  return path == "governor.verification" || path.rfind("governor.certificate_", 0) == 0 ||
         path == "governor.max_prediction_steps" || path == "chief.body_radius_km" ||
         path == "constraints.contact_speed_km_s" || path == "scenario.epoch";
}

}  // namespace internal

std::vector<ScenarioKey> ScenarioKeys() {
  using namespace internal;  // NOLINT(google-build-using-namespace): this module's own helpers
  std::vector<ScenarioKey> out;
  for (const auto& s : Specs()) {
    const bool required = IsRequired(s);
    const bool start = IsStartForm(s);
    const bool when_given = IsWhenGiven(s);
    out.push_back({s.path, KindName(s.kind), required, start, when_given,
                   required || start || when_given ? std::string() : FormatValue(DefaultValue(s)),
                   s.description});
  }
  return out;
}

}  // namespace ltsg::config
