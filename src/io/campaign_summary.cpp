// SPDX-License-Identifier: MIT
#include "ltsg/io/campaign_summary.hpp"

#include <fmt/format.h>

#include <limits>
#include <nlohmann/json.hpp>
#include <type_traits>

#include "io/json_read.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"

namespace ltsg::io {
namespace {

using json = nlohmann::ordered_json;
using G = record::GovernorSummary;

json PercentilesJson(const std::optional<record::Percentiles>& p) {
  if (!p) return json(nullptr);
  return json{{"p50", p->p50}, {"p95", p->p95}, {"p99", p->p99}, {"max", p->max}};
}

json GovernorJson(const record::GovernorSummary& g) {
  json j;
  for (const record::GovernorField& f : record::GovernorFields()) {
    const std::string key(f.name);
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(g.*m)>;
          const T& v = g.*m;
          if constexpr (std::is_same_v<T, std::optional<double>>) {
            j[key] = v ? json(*v) : json(nullptr);
          } else if constexpr (std::is_same_v<T, std::pair<double, double>>) {
            j[key] = {v.first, v.second};
          } else if constexpr (std::is_same_v<T, std::optional<record::Percentiles>>) {
            j[key] = PercentilesJson(v);
          } else {
            j[key] = v;
          }
        },
        f.member);
  }
  for (const sim::CounterField& c : sim::CounterFields()) j[c.name] = g.totals.*c.member;
  return j;
}

// Reading: every value type-checked, InputError naming the file and the key.
struct Reader {
  const std::string& source;
  double Number(const json& v, const std::string& key) const {
    if (!v.is_number()) throw InputError(source, key, "expected a number, got " + v.dump());
    return v.get<double>();
  }
  long Integer(const json& v, const std::string& key) const {
    return static_cast<long>(
        internal::JsonInteger(v, source, key, 0, std::numeric_limits<long>::max()));
  }
  std::string Text(const json& j, const char* key) const {
    if (!j.contains(key) || !j[key].is_string()) throw InputError(source, key, "expected a string");
    return j[key].get<std::string>();
  }
  std::optional<record::Percentiles> Pct(const json& v, const std::string& key) const {
    if (v.is_null()) return std::nullopt;
    if (!v.is_object()) throw InputError(source, key, "expected an object or null");
    record::Percentiles p;
    for (auto [name, out] : {std::pair{"p50", &p.p50}, std::pair{"p95", &p.p95},
                             std::pair{"p99", &p.p99}, std::pair{"max", &p.max}}) {
      if (!v.contains(name)) throw InputError(source, key + "." + name, "missing");
      *out = Number(v[name], key + "." + name);
    }
    return p;
  }
  record::GovernorSummary Governor(const std::string& name, const json& j) const {
    record::GovernorSummary g;
    g.governor = name;
    const std::string prefix = "governors." + name + ".";
    if (!j.is_object()) throw InputError(source, "governors." + name, "expected an object");
    if (!j.contains("runs")) throw InputError(source, prefix + "runs", "missing");
    for (const record::GovernorField& f : record::GovernorFields()) {
      const std::string key(f.name);
      if (!j.contains(key)) continue;  // written by an ltsg without this field: its default
      const json& v = j[key];
      const std::string where = prefix + key;
      std::visit(
          [&](auto m) {
            using T = std::remove_cvref_t<decltype(g.*m)>;
            T& out = g.*m;
            if constexpr (std::is_same_v<T, long>) {
              out = Integer(v, where);
            } else if constexpr (std::is_same_v<T, double>) {
              out = Number(v, where);
            } else if constexpr (std::is_same_v<T, std::optional<double>>) {
              out = v.is_null() ? std::nullopt : std::optional<double>(Number(v, where));
            } else if constexpr (std::is_same_v<T, std::pair<double, double>>) {
              if (!v.is_array() || v.size() != 2)
                throw InputError(source, where, "expected [low, high]");
              out = {Number(v[0], where), Number(v[1], where)};
            } else {
              out = Pct(v, where);
            }
          },
          f.member);
    }
    for (const sim::CounterField& c : sim::CounterFields())
      if (j.contains(c.name)) g.totals.*c.member = Integer(j[c.name], prefix + c.name);
    return g;
  }
};

}  // namespace

std::string GovernorSummaryJson(const record::GovernorSummary& g) { return GovernorJson(g).dump(); }

std::string CampaignSummaryJson(const record::CampaignSummary& s) {
  json j;
  j["scenario"] = s.scenario;
  j["scenario_hash"] = s.scenario_hash;
  if (s.faults_hash) j["faults_hash"] = *s.faults_hash;
  j["seed"] = s.seed;
  j["runs"] = s.runs;
  j["drawn"] = s.drawn;
  j["rejected"] = s.rejected;
  json govs = json::object();
  for (const record::GovernorSummary& g : s.governors) govs[g.governor] = GovernorJson(g);
  j["governors"] = govs;
  j["results_sha256"] = s.results_sha256;
  return j.dump(2) + "\n";
}

record::CampaignSummary ParseCampaignSummary(const std::string& text, const std::string& source) {
  const json j = internal::ParseJsonObject(text, source);
  const Reader rd{source};
  record::CampaignSummary s;
  s.scenario = rd.Text(j, "scenario");
  s.scenario_hash = rd.Text(j, "scenario_hash");
  if (j.contains("faults_hash")) s.faults_hash = rd.Text(j, "faults_hash");
  for (auto [key, out] : {std::pair{"runs", &s.runs}, std::pair{"drawn", &s.drawn},
                          std::pair{"rejected", &s.rejected}}) {
    if (!j.contains(key)) throw InputError(source, key, "missing");
    *out = rd.Integer(j[key], key);
  }
  if (!j.contains("seed") || !j["seed"].is_number_unsigned())
    throw InputError(source, "seed", "expected a non-negative integer");
  s.seed = j["seed"].get<std::uint64_t>();
  if (!j.contains("governors") || !j["governors"].is_object())
    throw InputError(source, "governors", "expected an object (governor -> summary)");
  for (const auto& [name, g] : j["governors"].items()) s.governors.push_back(rd.Governor(name, g));
  s.results_sha256 = rd.Text(j, "results_sha256");
  return s;
}

record::CampaignSummary ReadCampaignSummary(const std::string& path) {
  return ParseCampaignSummary(ReadTextFile(path), path);
}

}  // namespace ltsg::io
