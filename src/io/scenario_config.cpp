// SPDX-License-Identifier: MIT
#include "ltsg/io/scenario_config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <variant>

#include "ltsg/common/errors.hpp"
#include "ltsg/digest/sha256.hpp"
#include "ltsg/io/files.hpp"

namespace ltsg::io {
namespace {

enum class Kind { kDouble, kInt, kBool, kString, kVec3, kVec6 };
using Value = std::variant<double, std::int64_t, bool, std::string, std::vector<double>>;
// Returns an empty string when the value is valid, else the reason.
using Check = std::function<std::string(const Value&)>;

// Where a key's value goes in the Scenario and where its default comes from: the Scenario
// struct's own initializers (the library's defaults, scenario_config.hpp), one source for both.
struct Binding {
  std::function<void(Scenario&, const Value&)> set;
  std::function<Value(const Scenario&)> get;
};

enum class Need { kRequired, kOptional };
constexpr Need kRequired = Need::kRequired;
constexpr Need kOptional = Need::kOptional;

struct Default {
  Default(Need n) : need(n) {}  // NOLINT(google-explicit-constructor): the table reads better
  Need need;
  std::optional<std::int64_t> literal;  // keys assembled in Build (integers): their default
};
Default Literal(std::int64_t v) {
  Default d(kOptional);
  d.literal = v;
  return d;
}

struct KeySpec {
  const char* path;
  Kind kind;
  Default need;
  Check check;
  const char* description;
  Binding bind = {};  // empty: Build assembles the value with others
};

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

const char* KindName(Kind k) {
  switch (k) {
    case Kind::kDouble:
      return "float";
    case Kind::kInt:
      return "integer";
    case Kind::kBool:
      return "boolean";
    case Kind::kString:
      return "string";
    case Kind::kVec3:
      return "array of 3 floats";
    case Kind::kVec6:
      return "array of 6 floats";
  }
  return "?";
}

std::string FormatDouble(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep TOML floats floats
  return s;
}

std::string FormatValue(const Value& v) {
  struct Visitor {
    std::string operator()(double d) const { return FormatDouble(d); }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const {
      std::string out = "\"";
      for (char c : s) {
        if (c == '"' || c == '\\') {
          out += '\\';
          out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
        } else {
          out += c;
        }
      }
      return out + "\"";
    }
    std::string operator()(const std::vector<double>& a) const {
      std::string out = "[";
      for (std::size_t i = 0; i < a.size(); ++i) out += (i ? ", " : "") + FormatDouble(a[i]);
      return out + "]";
    }
  };
  return std::visit(Visitor{}, v);
}

// ---- range checks ----
Check Gt(double lo) {
  return [lo](const Value& v) -> std::string {
    const double d =
        std::holds_alternative<double>(v) ? std::get<double>(v) : double(std::get<std::int64_t>(v));
    return d > lo ? "" : fmt::format("must be > {}", lo);
  };
}
Check Ge(double lo) {
  return [lo](const Value& v) -> std::string {
    const double d =
        std::holds_alternative<double>(v) ? std::get<double>(v) : double(std::get<std::int64_t>(v));
    return d >= lo ? "" : fmt::format("must be >= {}", lo);
  };
}
Check Open(double lo, double hi) {
  return [lo, hi](const Value& v) -> std::string {
    const double d =
        std::holds_alternative<double>(v) ? std::get<double>(v) : double(std::get<std::int64_t>(v));
    return d > lo && d < hi ? "" : fmt::format("must be in ({}, {})", lo, hi);
  };
}
Check Closed(double lo, double hi) {
  return [lo, hi](const Value& v) -> std::string {
    const double d =
        std::holds_alternative<double>(v) ? std::get<double>(v) : double(std::get<std::int64_t>(v));
    return d >= lo && d <= hi ? "" : fmt::format("must be in [{}, {}]", lo, hi);
  };
}
Check AllGe(double lo) {
  return [lo](const Value& v) -> std::string {
    for (double d : std::get<std::vector<double>>(v))
      if (!(d >= lo)) return fmt::format("every entry must be >= {}", lo);
    return "";
  };
}
Check AllGt(double lo) {
  return [lo](const Value& v) -> std::string {
    for (double d : std::get<std::vector<double>>(v))
      if (!(d > lo)) return fmt::format("every entry must be > {}", lo);
    return "";
  };
}
// Integers: checked in 64 bits against the range their destination can hold and use, so that
// nothing is narrowed (4294967297 never becomes 1).
Check IntIn(std::int64_t lo, std::int64_t hi, const char* why = nullptr) {
  return [lo, hi, why](const Value& v) -> std::string {
    const std::int64_t i = std::get<std::int64_t>(v);
    if (i >= lo && i <= hi) return "";
    return fmt::format("must be in [{}, {}]{}{}", lo, hi, why ? ": " : "", why ? why : "");
  };
}
constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();

Check OneOf(std::vector<std::string> options) {
  return [options = std::move(options)](const Value& v) -> std::string {
    const auto& s = std::get<std::string>(v);
    for (const auto& o : options)
      if (s == o) return "";
    std::string all;
    for (const auto& o : options) all += (all.empty() ? "\"" : ", \"") + o + "\"";
    return "must be one of " + all;
  };
}
Check NonEmpty() {
  return [](const Value& v) -> std::string {
    return std::get<std::string>(v).empty() ? "must not be empty" : "";
  };
}
Check Any() {
  return [](const Value&) { return std::string(); };
}

const std::vector<KeySpec>& Specs() {
  static const std::vector<KeySpec> specs = {
      {"scenario.name", Kind::kString, kRequired, NonEmpty(), "short name used in outputs",
       To([](auto& s) -> auto& { return s.name; })},
      {"scenario.description", Kind::kString, kOptional, Any(), "free text",
       To([](auto& s) -> auto& { return s.description; })},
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
      {"deputy.dr_eci_km", Kind::kVec3, kRequired, Any(),
       "mean initial position relative to the Chief, ECI, km",
       To([](auto& s) -> auto& { return s.deputy_mean.dr_eci_km; })},
      {"deputy.dv_eci_km_s", Kind::kVec3, kRequired, Any(),
       "mean initial velocity relative to the Chief, ECI, km/s",
       To([](auto& s) -> auto& { return s.deputy_mean.dv_eci_km_s; })},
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
      {"governor.verification", Kind::kString, kOptional, OneOf({"full", "certified"}),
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

class Loader {
 public:
  Loader(std::string source, std::set<std::string> overridden)
      : source_(std::move(source)), overridden_(std::move(overridden)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& reason) const {
    const std::string where =
        overridden_.count(field) ? source_ + " (--set " + field + ")" : source_;
    throw InputError(where, field, reason);
  }

  void RejectUnknown(const toml::table& table, const std::string& prefix) {
    for (auto&& [key, node] : table) {
      const std::string path =
          prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
      const bool known_leaf = std::any_of(Specs().begin(), Specs().end(),
                                          [&](const KeySpec& s) { return path == s.path; });
      if (known_leaf) continue;
      if (const char* why = RetiredKeyReason(path)) Fail(path, why);
      if (IsSection(path)) {
        if (const toml::table* sub = node.as_table()) {
          RejectUnknown(*sub, path);
          continue;
        }
        Fail(path,
             fmt::format("wrong type: expected a table [{}], got a {}", path, TypeName(node)));
      }
      Fail(path, "unknown key" + Suggestion(path));
    }
  }

  static std::string TypeName(const toml::node& node) {
    switch (node.type()) {
      case toml::node_type::table:
        return "table";
      case toml::node_type::array:
        return "array";
      case toml::node_type::string:
        return "string";
      case toml::node_type::integer:
        return "integer";
      case toml::node_type::floating_point:
        return "float";
      case toml::node_type::boolean:
        return "boolean";
      case toml::node_type::date:
        return "date";
      case toml::node_type::time:
        return "time";
      case toml::node_type::date_time:
        return "date-time";
      default:
        return "value";
    }
  }

  double ReadNumber(const std::string& path, const toml::node& node) const {
    double d;
    if (const auto* f = node.as_floating_point()) {
      d = f->get();
    } else if (const auto* i = node.as_integer()) {
      d = static_cast<double>(i->get());
    } else {
      Fail(path, fmt::format("wrong type: expected a float, got a {}", TypeName(node)));
    }
    if (!std::isfinite(d)) Fail(path, fmt::format("= {}: must be finite", FormatDouble(d)));
    return d;
  }

  Value Read(const KeySpec& spec, const toml::node& node) const {
    const std::string path = spec.path;
    switch (spec.kind) {
      case Kind::kDouble:
        return ReadNumber(path, node);
      case Kind::kInt:
        if (const auto* i = node.as_integer()) return i->get();
        Fail(path, fmt::format("wrong type: expected an integer, got a {}", TypeName(node)));
      case Kind::kBool:
        if (const auto* b = node.as_boolean()) return b->get();
        Fail(path, fmt::format("wrong type: expected a boolean, got a {}", TypeName(node)));
      case Kind::kString:
        if (const auto* s = node.as_string()) return std::string(s->get());
        Fail(path, fmt::format("wrong type: expected a string, got a {}", TypeName(node)));
      case Kind::kVec3:
      case Kind::kVec6: {
        const std::size_t n = spec.kind == Kind::kVec3 ? 3 : 6;
        const toml::array* arr = node.as_array();
        if (arr == nullptr)
          Fail(path, fmt::format("wrong type: expected an {}, got a {}", KindName(spec.kind),
                                 TypeName(node)));
        if (arr->size() != n)
          Fail(path, fmt::format("expected {} entries, got {}", n, arr->size()));
        std::vector<double> out;
        for (std::size_t i = 0; i < n; ++i)
          out.push_back(ReadNumber(fmt::format("{}[{}]", path, i), *arr->get(i)));
        return out;
      }
    }
    Fail(path, "unsupported kind");
  }

  std::map<std::string, Value> Resolve(const toml::table& root) {
    RejectUnknown(root, "");
    std::map<std::string, Value> values;
    for (const auto& spec : Specs()) {
      const toml::node* node = root.at_path(spec.path).node();
      Value v;
      if (node == nullptr) {
        if (IsRequired(spec)) Fail(spec.path, "missing required key");
        v = DefaultValue(spec);
      } else {
        v = Read(spec, *node);
      }
      if (const std::string why = spec.check(v); !why.empty())
        Fail(spec.path, fmt::format("= {}: {}", FormatValue(v), why));
      values[spec.path] = v;
    }
    return values;
  }

 private:
  std::string source_;
  std::set<std::string> overridden_;
};

toml::table ParseToml(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(source, "",
                     fmt::format("TOML syntax error at line {}, column {}: {}", b.line, b.column,
                                 e.description()));
  }
}

// Inserts one --set assignment into the table; returns its key.
std::string ApplyOverride(toml::table& root,
                          const std::string& assignment,
                          const std::string& source) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(source + " (--set)", assignment, "expected KEY=VALUE");
  std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (const char* why = RetiredKeyReason(key)) throw InputError(source + " (--set)", key, why);
  if (!std::any_of(Specs().begin(), Specs().end(), [&](const KeySpec& s) { return key == s.path; }))
    throw InputError(source + " (--set)", key, "unknown key" + Suggestion(key));
  if (text.find_first_of("\n\r") != std::string::npos)
    throw InputError(source + " (--set)", key,
                     "the value holds a line break: one --set sets one key (repeat --set for "
                     "more)");
  toml::table parsed;
  bool as_toml = true;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    as_toml = false;
  }
  if (as_toml && parsed.size() != 1) as_toml = false;
  const std::string_view digits = !text.empty() && (text[0] == '-' || text[0] == '+')
                                      ? std::string_view(text).substr(1)
                                      : std::string_view(text);
  if (!as_toml && !digits.empty() && digits.find_first_not_of("0123456789_") == digits.npos)
    throw InputError(source + " (--set)", key,
                     fmt::format("= {}: out of the range of a TOML integer (a signed 64-bit "
                                 "integer, at most 9223372036854775807)",
                                 text));
  toml::table* table = &root;
  std::size_t start = 0;
  for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
    const std::string part = key.substr(start, dot - start);
    if (!table->contains(part)) table->insert(part, toml::table{});
    table = table->get(part)->as_table();
    if (table == nullptr)
      throw InputError(source + " (--set)", key, "'" + part + "' is not a table in the file");
    start = dot + 1;
  }
  const std::string leaf = key.substr(start);
  if (as_toml) {
    table->insert_or_assign(leaf, *parsed.get("v"));
  } else {
    table->insert_or_assign(leaf, text);  // bare word: a string, e.g. approach=+vbar
  }
  return key;
}

// Which sections ResolvedToml writes.
enum class Sections {
  kAll,
  kNominal,  ///< without [learning], [faults] and the verification keys: what datasets and
             ///< models depend on, so hybrid parameters, faults and the verification procedure
             ///< (same verdicts either way, docs/certificate.md) change without invalidating them
  kFaults,   ///< [faults] only
};

// Keys that choose how a verdict is reached, never the verdict: certified and full verification
// accept and reject the same shifts (property-tested), at any check period or table extent.
// The prediction budget is a flight rule like the hybrid rule: campaigns record it in their
// manifest, and datasets refuse it (labels are the unbounded bisection's).
// The body radius only validates the orbit: it changes no flight. The contact speed only judges
// the flown outcome (docked or hard contact): no prediction reads it.
bool IsVerificationKey(const std::string& path) {
  return path == "governor.verification" || path.rfind("governor.certificate_", 0) == 0 ||
         path == "governor.max_prediction_steps" || path == "chief.body_radius_km" ||
         path == "constraints.contact_speed_km_s";
}

std::string ResolvedToml(const std::map<std::string, Value>& values, Sections which) {
  std::string out = "# Resolved ltsg scenario: every key, defaults filled in.\n";
  std::string section;
  for (const auto& spec : Specs()) {
    const std::string path = spec.path;
    const std::string sec = path.substr(0, path.find('.'));
    if (which == Sections::kNominal &&
        (sec == "learning" || sec == "faults" || IsVerificationKey(path)))
      continue;
    if (which == Sections::kFaults && sec != "faults") continue;
    if (sec != section) {
      out += "\n[" + sec + "]\n";
      section = sec;
    }
    out += path.substr(path.find('.') + 1) + " = " + FormatValue(values.at(path)) + "\n";
  }
  return out;
}

// Memory per table node: ephemeris (9 doubles), gain (18), and the certificate's Jacobians
// while it is built (54); per mission step: one recorded TrajectorySample.
constexpr double kBytesPerTableNode = 8.0 * (9 + 18 + 54);
constexpr double kMaxModelBytes = 4.0 * (1u << 30);    // 4 GiB
constexpr double kMaxHorizonSteps = 1e7;               // one prediction: ~1 s at 100 ns a step
constexpr double kMaxMissionBytes = 4.0 * (1u << 30);  // the recorded time histories

// Sizes derived from the input, estimated before anything is allocated or flown: a scenario
// that would not fit in memory, or whose one prediction would take hours, is an input error
// naming the key and the estimate.
template <typename Loader_>
void CheckSizes(const Scenario& s, double body_radius_km, const Loader_& loader) {
  const auto& cl = s.closed_loop;
  const double perigee = s.chief.a_km * (1.0 - s.chief.e);
  if (!(perigee > body_radius_km))
    loader.Fail("chief.a_km",
                fmt::format("= {}: the perigee a (1 - e) = {:.6g} km is inside the central body "
                            "(chief.body_radius_km = {})",
                            FormatDouble(s.chief.a_km), perigee, FormatDouble(body_radius_km)));
  const double period =
      2.0 * std::numbers::pi * std::sqrt(std::pow(s.chief.a_km, 3) / cl.mu_km3_s2);
  const double nodes = std::ceil(period / cl.table_step_s);
  if (nodes * kBytesPerTableNode > kMaxModelBytes)
    loader.Fail("controller.table_step_s",
                fmt::format("= {}: one Chief period ({:.6g} s) would take {:.3g} table nodes, "
                            "about {:.3g} GB (at most {:.3g} GB)",
                            FormatDouble(cl.table_step_s), period, nodes,
                            nodes * kBytesPerTableNode / 1e9, kMaxModelBytes / 1e9));
  const double horizon = std::ceil(period / cl.dt_s);
  if (horizon > kMaxHorizonSteps)
    loader.Fail("controller.dt_s",
                fmt::format("= {}: one prediction would take {:.3g} control steps (one Chief "
                            "period of {:.6g} s; at most {:.3g})",
                            FormatDouble(cl.dt_s), horizon, period, kMaxHorizonSteps));
  const double steps = std::ceil(s.mission.duration_periods * period / cl.dt_s);
  const double bytes = steps * static_cast<double>(sizeof(sim::TrajectorySample));
  if (bytes > kMaxMissionBytes)
    loader.Fail("mission.duration_periods",
                fmt::format("= {}: {:.3g} control steps, whose time histories take about {:.3g} "
                            "GB (at most {:.3g} GB)",
                            FormatDouble(s.mission.duration_periods), steps, bytes / 1e9,
                            kMaxMissionBytes / 1e9));
  // The bisection ends when its bracket is below the tolerance: a tolerance under the
  // resolution of a double at half a period never would.
  const double resolution = std::ldexp(0.5 * period, -52);
  if (s.tsg.tolerance_s < resolution)
    loader.Fail("governor.tolerance_s",
                fmt::format("= {}: below the resolution of a shift of half a period ({:.3g} s), "
                            "where the bisection could not end",
                            FormatDouble(s.tsg.tolerance_s), resolution));
}

// Largest ratio of two LQR weights: past it the Riccati iteration works with a matrix whose
// condition number exceeds what a double resolves (16 digits) and its iterate stops being finite.
constexpr double kMaxWeightRatio = 1e12;
// Largest navigation velocity noise accepted, km/s: far above any rendezvous relative speed.
constexpr double kMaxNavVelocitySigmaKmS = 1.0;

// The LQR weights admit a stabilizing DARE solution: every position axis weighted (else a
// position mode is undetectable) and no two weights further apart than kMaxWeightRatio.
template <typename Loader_>
void CheckWeights(const Eigen::Matrix<double, 6, 1>& q,
                  const Eigen::Vector3d& r,
                  const Loader_& loader) {
  for (int i = 0; i < 3; ++i)
    if (!(q[i] > 0.0))
      loader.Fail("controller.q_diag",
                  fmt::format("entry {} (position axis {}) = {}: every position axis needs a "
                              "positive weight, or the LQR cannot see it (the DARE has no "
                              "stabilizing solution)",
                              i, i, FormatDouble(q[i])));
  double lo = r.minCoeff(), hi = r.maxCoeff();
  for (int i = 0; i < 6; ++i)
    if (q[i] > 0.0) {
      lo = std::min(lo, q[i]);
      hi = std::max(hi, q[i]);
    }
  if (hi > kMaxWeightRatio * lo)
    loader.Fail(lo == r.minCoeff() ? "controller.r_diag" : "controller.q_diag",
                fmt::format("the weights of controller.q_diag and controller.r_diag span {:.3g} "
                            "to {:.3g}, a ratio above {:.0e}: the Riccati iteration cannot "
                            "resolve it in double precision",
                            lo, hi, kMaxWeightRatio));
}

// Every bound key has been set from its binding; Build assembles what several keys make
// together and checks what no single key can.
Scenario Build(const std::map<std::string, Value>& v,
               const std::string& source,
               const Loader& loader) {
  auto i = [&](const char* k) { return static_cast<int>(std::get<std::int64_t>(v.at(k))); };
  Scenario s;
  for (const KeySpec& spec : Specs())
    if (spec.bind.set) spec.bind.set(s, v.at(spec.path));
  s.source = source;
  auto& cl = s.closed_loop;
  cl.gains.dt_s = cl.dt_s;
  const double ratio = s.update_period_s / cl.dt_s;
  const double rounded = std::round(ratio);
  if (std::abs(ratio - rounded) > 1e-9 * std::max(1.0, ratio) || rounded < 1.0) {
    loader.Fail("governor.update_period_s",
                fmt::format("= {}: must be a positive integer multiple of controller.dt_s = {}",
                            FormatDouble(s.update_period_s), FormatDouble(cl.dt_s)));
  }
  const double period_s =
      2.0 * std::numbers::pi * std::sqrt(std::pow(s.chief.a_km, 3) / cl.mu_km3_s2);
  if (s.update_period_s > period_s)
    loader.Fail("governor.update_period_s",
                fmt::format("= {}: longer than one Chief period ({:.6g} s), the horizon every "
                            "update verifies",
                            FormatDouble(s.update_period_s), period_s));
  CheckWeights(cl.gains.q_diag, cl.gains.r_diag, loader);
  if (!(cl.constraints.r_contact_km < cl.constraints.g1_km))
    loader.Fail(
        "constraints.r_contact_km",
        fmt::format("= {}: must be below constraints.g1_km = {} (contact happens inside "
                    "the soft-docking range)",
                    FormatDouble(cl.constraints.r_contact_km), FormatDouble(cl.constraints.g1_km)));
  const double range_km = s.deputy_mean.dr_eci_km.norm();
  if (s.mission.faults.nav_position_sigma_km > 0.0 &&
      s.mission.faults.nav_position_sigma_km >= range_km)
    loader.Fail("faults.nav_position_sigma_km",
                fmt::format("= {}: must be below the initial range |deputy.dr_eci_km| = {:.6g} "
                            "km (an error as large as the range leaves nothing to navigate by)",
                            FormatDouble(s.mission.faults.nav_position_sigma_km), range_km));
  if (s.mission.faults.nav_velocity_sigma_km_s > kMaxNavVelocitySigmaKmS)
    loader.Fail("faults.nav_velocity_sigma_km_s",
                fmt::format("= {}: must be at most {} km/s (relative speeds of a rendezvous are "
                            "far below)",
                            FormatDouble(s.mission.faults.nav_velocity_sigma_km_s),
                            kMaxNavVelocitySigmaKmS));
  s.mission.update_every_steps = static_cast<int>(rounded);
  CheckSizes(s, s.body_radius_km, loader);
  if (i("learning.window_initial") > 0)
    s.phases.phases.push_back({learn::PhaseKind::kInitial, i("learning.window_initial")});
  s.phases.phases.push_back({learn::PhaseKind::kFar, i("learning.window_far")});
  s.phases.phases.push_back({learn::PhaseKind::kNear, i("learning.window_near")});
  s.hybrid.tsg = s.tsg;  // the hybrid governor's fallback flies the scenario's TSG
  const auto& c = cl.constraints;
  const auto& f = s.mission.faults;
  if (f.tighten_cone_deg * std::numbers::pi / 180.0 >= c.cone_half_angle_rad) {
    loader.Fail("faults.tighten_cone_deg",
                fmt::format("= {}: must be below constraints.cone_half_angle_deg",
                            FormatDouble(f.tighten_cone_deg)));
  }
  if (f.tighten_g3_km_s > c.g3_km_s) {
    loader.Fail("faults.tighten_g3_km_s", fmt::format("= {}: must be at most constraints.g3_km_s",
                                                      FormatDouble(f.tighten_g3_km_s)));
  }
  s.resolved_toml = ResolvedToml(v, Sections::kAll);
  s.hash = digest::Sha256Hex(ResolvedToml(v, Sections::kNominal));
  if (f.tighten_position_km > c.r_contact_km) {
    loader.Fail("faults.tighten_position_km",
                fmt::format("= {}: must be at most constraints.r_contact_km",
                            FormatDouble(f.tighten_position_km)));
  }
  // The governor's tightened constraints (the checks above keep Tightened from throwing): the
  // eroded cone's apex lies margin / sin(alpha') behind the Chief; beyond the shrunk contact
  // radius no position is both in the cone and docked, and the approach would stall.
  const constraints::ConstraintOptions tight = f.Tightened(c);
  const double sin_t = std::sin(tight.cone_half_angle_rad);
  if (tight.cone_margin_km > 0.0 && tight.cone_margin_km / sin_t >= tight.r_contact_km) {
    loader.Fail("faults.tighten_position_km",
                fmt::format("= {}: the eroded cone's apex ({:.4g} km from the Chief) lies outside "
                            "the shrunk contact radius ({:.4g} km), so docking is impossible; "
                            "keep it below {:.4g} km",
                            FormatDouble(f.tighten_position_km), tight.cone_margin_km / sin_t,
                            tight.r_contact_km, c.r_contact_km / (1.0 + 1.0 / sin_t)));
  }
  if (f.PlantFaulty() || f.Tightens())
    s.faults_hash = digest::Sha256Hex(ResolvedToml(v, Sections::kFaults));
  return s;
}

}  // namespace

Scenario ParseScenario(std::string_view text,
                       const std::string& source,
                       const std::vector<std::string>& overrides) {
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos)
    throw InputError(source, "", "file is empty");
  toml::table root = ParseToml(text, source);
  std::set<std::string> overridden;
  for (const auto& o : overrides) overridden.insert(ApplyOverride(root, o, source));
  Loader loader(source, overridden);
  return Build(loader.Resolve(root), source, loader);
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  CheckExists(path, ExitCode::kInput);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) throw InputError(path, "", "is a directory, expected a TOML file");
  std::string text;
  try {
    text = ReadTextFile(path);
  } catch (const IoError&) {
    throw InputError(path, "", "cannot be opened for reading");
  }
  return ParseScenario(text, path, overrides);
}

std::vector<ScenarioKey> ScenarioKeys() {
  std::vector<ScenarioKey> out;
  for (const auto& s : Specs()) {
    const bool required = IsRequired(s);
    out.push_back({s.path, KindName(s.kind), required,
                   required ? std::string() : FormatValue(DefaultValue(s)), s.description});
  }
  return out;
}

}  // namespace ltsg::io
