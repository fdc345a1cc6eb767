// SPDX-License-Identifier: MIT
// Reading a scenario: TOML text and --set overrides, every key through the key table, the
// Scenario assembled and checked across keys, its canonical text and hashes.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "config/scenario_internal.hpp"
#include "ltsg/config/scenario.hpp"
#include "ltsg/digest/sha256.hpp"

namespace ltsg::config {
namespace internal {
namespace {

std::string TomlTypeName(const toml::node& node) {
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

}  // namespace

void Loader::RejectUnknown(const toml::table& table, const std::string& prefix) const {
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
           fmt::format("wrong type: expected a table [{}], got a {}", path, TomlTypeName(node)));
    }
    Fail(path, "unknown key" + Suggestion(path));
  }
}

double Loader::ReadNumber(const std::string& path, const toml::node& node) const {
  double d;
  if (const auto* f = node.as_floating_point()) {
    d = f->get();
  } else if (const auto* i = node.as_integer()) {
    d = static_cast<double>(i->get());
  } else {
    Fail(path, fmt::format("wrong type: expected a float, got a {}", TomlTypeName(node)));
  }
  if (!std::isfinite(d)) Fail(path, fmt::format("= {}: must be finite", FormatDouble(d)));
  return d;
}

std::vector<double> Loader::ReadVector(const std::string& path,
                                       const toml::array& arr,
                                       std::size_t n) const {
  if (arr.size() != n) Fail(path, fmt::format("expected {} entries, got {}", n, arr.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(ReadNumber(fmt::format("{}[{}]", path, i), *arr.get(i)));
  return out;
}

Value Loader::Read(const KeySpec& spec, const toml::node& node) const {
  const std::string path = spec.path;
  switch (spec.kind) {
    case Kind::kDouble:
      return ReadNumber(path, node);
    case Kind::kInt:
      if (const auto* i = node.as_integer()) return i->get();
      Fail(path, fmt::format("wrong type: expected an integer, got a {}", TomlTypeName(node)));
    case Kind::kBool:
      if (const auto* b = node.as_boolean()) return b->get();
      Fail(path, fmt::format("wrong type: expected a boolean, got a {}", TomlTypeName(node)));
    case Kind::kString:
      if (const auto* s = node.as_string()) return std::string(s->get());
      Fail(path, fmt::format("wrong type: expected a string, got a {}", TomlTypeName(node)));
    case Kind::kVec3:
    case Kind::kVec6: {
      const std::size_t n = spec.kind == Kind::kVec3 ? 3 : 6;
      if (const toml::array* arr = node.as_array()) return ReadVector(path, *arr, n);
      Fail(path, fmt::format("wrong type: expected an {}, got a {}", KindName(spec.kind),
                             TomlTypeName(node)));
    }
  }
  Fail(path, "unsupported kind");
}

std::map<std::string, Value> Loader::Resolve(const toml::table& root) const {
  RejectUnknown(root, "");
  std::map<std::string, Value> values;
  for (const auto& spec : Specs()) {
    const toml::node* node = root.at_path(spec.path).node();
    Value v;
    if (node == nullptr) {
      if (IsStartForm(spec) || IsWhenGiven(spec)) continue;  // ResolveStart; or absent
      if (IsRequired(spec)) Fail(spec.path, "missing required key");
      v = DefaultValue(spec);
    } else {
      v = Read(spec, *node);
    }
    if (const std::string why = spec.check(v); !why.empty())
      Fail(spec.path, fmt::format("= {}: {}", FormatValue(v), why));
    values[spec.path] = v;
  }
  values["deputy.start_form"] = ResolveStart(values);
  const bool p = values.count("dispersion.position_sigma_vnb_km") > 0;
  const bool v = values.count("dispersion.velocity_sigma_vnb_km_s") > 0;
  if (p != v)
    Fail(p ? "dispersion.velocity_sigma_vnb_km_s" : "dispersion.position_sigma_vnb_km",
         "missing: a dispersion in VNB needs both dispersion.position_sigma_vnb_km and "
         "dispersion.velocity_sigma_vnb_km_s");
  return values;
}

}  // namespace internal

namespace {

using namespace internal;  // NOLINT(google-build-using-namespace): this module's own helpers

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
  kNominal,  ///< without [learning], [faults], [mpc] and the verification keys: what datasets and
             ///< models depend on, so hybrid parameters, faults and the verification procedure
             ///< (same verdicts either way, docs/certificate.md) change without invalidating them
  kFaults,   ///< [faults] only
  kMpc,      ///< [mpc] only: the MPC peer's options, bound by campaigns that fly it
  kLoop,     ///< Scenario::loop_hash's keys
};

// The keys of Sections::kLoop.
bool IsLoopKey(const std::string& path) {
  const std::string sec = path.substr(0, path.find('.'));
  if (sec == "controller" || sec == "constraints") return true;
  if (sec == "governor") return !IsVerificationKey(path);
  return path == "deputy.u_max_km_s2" || path == "chief.mu_km3_s2" ||
         path == "chief.body_radius_km";
}

std::string ResolvedToml(const std::map<std::string, Value>& values, Sections which) {
  std::string out = "# Resolved ltsg scenario: every key, defaults filled in.\n";
  std::string section;
  for (const auto& spec : Specs()) {
    const std::string path = spec.path;
    const std::string sec = path.substr(0, path.find('.'));
    if (which == Sections::kNominal &&
        (sec == "learning" || sec == "faults" || sec == "mpc" || IsVerificationKey(path)))
      continue;
    if (which == Sections::kFaults && sec != "faults") continue;
    if (which == Sections::kMpc && sec != "mpc") continue;
    if (which == Sections::kLoop && !IsLoopKey(path)) continue;
    const auto value = values.find(path);
    if (value == values.end()) continue;  // a start form not given
    if (sec != section) {
      out += "\n[" + sec + "]\n";
      section = sec;
    }
    const std::string line =
        path.substr(path.find('.') + 1) + " = " + FormatValue(value->second) + "\n";
    if (!IsStartForm(spec) || IsEciStartKey(path)) {
      out += line;
    } else if (which == Sections::kAll) {  // the form given, as a comment: ECI is what flies
      out += "# given, made dr_eci_km and dv_eci_km_s: " + line;
    }
  }
  return out;
}

// Every bound key has been set from its binding; Build assembles what several keys make
// together once CheckAcrossKeys has checked what no single key can.
Scenario Build(const std::map<std::string, Value>& v,
               const std::string& source,
               const Loader& loader) {
  auto i = [&](const char* k) { return static_cast<int>(std::get<std::int64_t>(v.at(k))); };
  Scenario s;
  for (const KeySpec& spec : Specs())
    if (spec.bind.set && v.count(spec.path) > 0) spec.bind.set(s, v.at(spec.path));
  s.source = source;
  s.start_form = std::get<std::string>(v.at("deputy.start_form"));
  s.closed_loop.gains.dt_s = s.closed_loop.dt_s;
  CheckAcrossKeys(s, loader);
  s.mission.update_every_steps =
      static_cast<int>(std::round(s.update_period_s / s.closed_loop.dt_s));
  if (i("learning.window_initial") > 0)
    s.phases.phases.push_back({learn::PhaseKind::kInitial, i("learning.window_initial")});
  s.phases.phases.push_back({learn::PhaseKind::kFar, i("learning.window_far")});
  s.phases.phases.push_back({learn::PhaseKind::kNear, i("learning.window_near")});
  s.resolved_toml = ResolvedToml(v, Sections::kAll);
  s.hash = digest::Sha256Hex(ResolvedToml(v, Sections::kNominal));
  s.mpc_hash = digest::Sha256Hex(ResolvedToml(v, Sections::kMpc));
  s.loop_hash = digest::Sha256Hex(ResolvedToml(v, Sections::kLoop));
  const auto& f = s.mission.faults;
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
  Loader::LetOverriddenStartWin(root, overridden);
  Loader loader(source, overridden);
  return Build(loader.Resolve(root), source, loader);
}

}  // namespace ltsg::config
