// SPDX-License-Identifier: MIT
// The scenario's keys inside the config module (docs/architecture.md): the values a key can
// hold and their checks, the key table, and the loader's failure path.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "config/toml_internal.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/config/scenario.hpp"

namespace ltsg::config::internal {

// ---- values and their checks (scenario_values.cpp) ----
enum class Kind { kDouble, kInt, kBool, kString, kVec3, kVec6 };
using Value = std::variant<double, std::int64_t, bool, std::string, std::vector<double>>;
// Returns an empty string when the value is valid, else the reason.
using Check = std::function<std::string(const Value&)>;

const char* KindName(Kind k);
/// A TOML float as written back: "1.0", never "1".
std::string FormatDouble(double v);
/// A value in TOML syntax.
std::string FormatValue(const Value& v);

Check Gt(double lo);
Check Ge(double lo);
Check Open(double lo, double hi);
Check Closed(double lo, double hi);
Check AllGe(double lo);
Check AllGt(double lo);
// Integers: checked in 64 bits against the range their destination can hold and use, so that
// nothing is narrowed (4294967297 never becomes 1).
Check IntIn(std::int64_t lo, std::int64_t hi, const char* why = nullptr);
inline constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
Check OneOf(std::vector<std::string> options);
Check NonEmpty();
Check Any();

// ---- the key table (scenario_keys.cpp) ----
// Where a key's value goes in the Scenario and where its default comes from: the Scenario
// struct's own initializers (the library's defaults, ltsg/config/scenario.hpp), one source for
// both.
struct Binding {
  std::function<void(Scenario&, const Value&)> set;
  std::function<Value(const Scenario&)> get;
};

// kStart: one of the Deputy's start forms (ECI, VNB, LVLH, elements); exactly one form is given,
// and the resolved scenario holds the ECI values it makes (ResolveStart).
// kWhenGiven: optional without a default; absent, it is in neither the resolved scenario nor
// its hash (a key added so keeps every earlier hash).
enum class Need { kRequired, kOptional, kStart, kWhenGiven };
constexpr Need kRequired = Need::kRequired;
constexpr Need kOptional = Need::kOptional;
constexpr Need kStart = Need::kStart;
constexpr Need kWhenGiven = Need::kWhenGiven;

struct Default {
  Default(Need n) : need(n) {}  // NOLINT(google-explicit-constructor): the table reads better
  Need need;
  std::optional<std::int64_t> literal;  // keys assembled in Build (integers): their default
};
inline Default Literal(std::int64_t v) {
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

const std::vector<KeySpec>& Specs();
/// Why a key that existed once went, or nullptr.
const char* RetiredKeyReason(const std::string& path);
bool IsRequired(const KeySpec& spec);
inline bool IsStartForm(const KeySpec& spec) { return spec.need.need == kStart; }
inline bool IsWhenGiven(const KeySpec& spec) { return spec.need.need == kWhenGiven; }
/// The ECI start keys, which the resolved scenario always holds.
inline bool IsEciStartKey(const std::string& path) {
  return path == "deputy.dr_eci_km" || path == "deputy.dv_eci_km_s";
}
/// The default of an optional key: the default Scenario's value, or the literal of a key that
/// Build assembles. Returned by value, never as an optional<Value> (GCC 12 warns wrongly
/// about the variant's vector under the sanitizers).
Value DefaultValue(const KeySpec& spec);
/// "; did you mean 'KEY'?" for the closest known key, or "".
std::string Suggestion(const std::string& path);
/// True when `path` is a section ("chief") or a sub-table of the table.
bool IsSection(const std::string& path);
// Keys that choose how a verdict is reached, never the verdict: certified and full verification
// accept and reject the same shifts (property-tested), at any check period or table extent.
// The prediction budget is a flight rule like the hybrid rule: campaigns record it in their
// manifest, and datasets refuse it (labels are the unbounded bisection's).
// The body radius only validates the orbit, and the epoch only labels the clock (Keplerian
// motion, no Earth rotation): they change no flight. The contact speed only judges
// the flown outcome (docked or hard contact): no prediction reads it.
bool IsVerificationKey(const std::string& path);

// ---- the loader (scenario_loader.cpp) and the checks across keys (scenario_checks.cpp) ----
/// Reads a TOML table through the key table; every failure is an InputError naming the file (and
/// the --set that gave the key) and the key.
class Loader {
 public:
  Loader(std::string source, std::set<std::string> overridden)
      : source_(std::move(source)), overridden_(std::move(overridden)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& reason) const {
    const std::string where =
        overridden_.count(field) ? source_ + " (--set " + field + ")" : source_;
    throw InputError(where, field, reason);
  }
  /// Every key's value: read, defaulted or refused, then checked; the start converted to ECI.
  std::map<std::string, Value> Resolve(const toml::table& root) const;
  /// A --set of a start form's key replaces the file's start: the keys of the other forms are
  /// dropped from `root` (scenario_start.cpp).
  static void LetOverriddenStartWin(toml::table& root, const std::set<std::string>& overridden);
  /// Checks that exactly one start form is given, whole, and sets the ECI start keys from it
  /// (scenario_start.cpp). Returns the form: "eci", "vnb", "lvlh" or "elements".
  std::string ResolveStart(std::map<std::string, Value>& values) const;

 private:
  void RejectUnknown(const toml::table& table, const std::string& prefix) const;
  double ReadNumber(const std::string& path, const toml::node& node) const;
  std::vector<double> ReadVector(const std::string& path,
                                 const toml::array& arr,
                                 std::size_t n) const;
  Value Read(const KeySpec& spec, const toml::node& node) const;

  std::string source_;
  std::set<std::string> overridden_;
};

/// The perigee clears the body, and the tables, one prediction and the recorded histories fit
/// in memory and time: checked before anything is allocated or flown.
void CheckSizes(const Scenario& s, const Loader& loader);
/// The LQR weights admit a stabilizing DARE solution.
void CheckWeights(const Scenario& s, const Loader& loader);
/// The fault tightenings leave a constraint to fly and a docking to reach.
void CheckFaults(const Scenario& s, const Loader& loader);
/// What no single key can check: the update period against dt_s and the period, the contact
/// radius, the navigation noise, the fault tightenings.
void CheckAcrossKeys(const Scenario& s, const Loader& loader);

}  // namespace ltsg::config::internal
