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
using G = GovernorSummary;

constexpr GovernorField kFields[] = {
    {"runs", "", &G::runs, false, "runs flown"},
    {"success_rate", "1", &G::success_rate, false, "successes / runs"},
    {"failures", "", &G::failures, false, "runs that did not succeed"},
    {"violations_total", "", &G::violations_total, false, "violating steps over every run"},
    {"delta_v_mean_km_s", "km/s", &G::delta_v_mean_km_s, false, "mean delta-V of a run"},
    {"update_time_mean_s", "s", &G::update_time_mean_s, true, "mean active update"},
    {"update_time_max_s", "s", &G::update_time_max_s, true, "worst active update"},
    {"bisections_avoided", "1", &G::bisections_avoided, false,
     "1 - bisection updates / active updates"},
    {"fallback_rate", "1", &G::fallback_rate, false, "bisection updates / active updates"},
    {"inference_time_mean_s", "s", &G::inference_time_mean_s, true,
     "in the predictor, per active update"},
    {"verification_time_mean_s", "s", &G::verification_time_mean_s, true,
     "verifying predicted shifts, per active update"},
    {"bisection_time_mean_s", "s", &G::bisection_time_mean_s, true,
     "in bisections, per active update"},
    {"max_h1", "1", &G::max_h1, false, "worst line-of-sight cone value over the runs"},
    {"max_h3_km_s", "km/s", &G::max_h3_km_s, false, "worst soft-docking value over the runs"},
    {"successes", "", &G::successes, false, "runs that succeeded"},
    {"success_rate_wilson95", "1", &G::success_rate_wilson95, false,
     "95 % Wilson score interval of the success rate"},
    {"delta_v_km_s_percentiles", "km/s", &G::delta_v_km_s_percentiles, false, "delta-V over runs"},
    {"update_time_mean_s_percentiles", "s", &G::update_time_mean_s_percentiles, true,
     "each run's mean update, over runs"},
    {"update_time_max_s_percentiles", "s", &G::update_time_max_s_percentiles, true,
     "each run's worst update, over runs"},
    {"update_time_s_percentiles", "s", &G::update_time_s_percentiles, true,
     "every active update of every run"},
};

json PercentilesJson(const std::optional<Percentiles>& p) {
  if (!p) return json(nullptr);
  return json{{"p50", p->p50}, {"p95", p->p95}, {"p99", p->p99}, {"max", p->max}};
}

json GovernorJson(const GovernorSummary& g) {
  json j;
  for (const GovernorField& f : kFields) {
    const std::string key(f.name);
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(g.*m)>;
          const T& v = g.*m;
          if constexpr (std::is_same_v<T, std::optional<double>>) {
            j[key] = v ? json(*v) : json(nullptr);
          } else if constexpr (std::is_same_v<T, std::pair<double, double>>) {
            j[key] = {v.first, v.second};
          } else if constexpr (std::is_same_v<T, std::optional<Percentiles>>) {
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
  std::optional<Percentiles> Pct(const json& v, const std::string& key) const {
    if (v.is_null()) return std::nullopt;
    if (!v.is_object()) throw InputError(source, key, "expected an object or null");
    Percentiles p;
    for (auto [name, out] : {std::pair{"p50", &p.p50}, std::pair{"p95", &p.p95},
                             std::pair{"p99", &p.p99}, std::pair{"max", &p.max}}) {
      if (!v.contains(name)) throw InputError(source, key + "." + name, "missing");
      *out = Number(v[name], key + "." + name);
    }
    return p;
  }
  GovernorSummary Governor(const std::string& name, const json& j) const {
    GovernorSummary g;
    g.governor = name;
    const std::string prefix = "governors." + name + ".";
    if (!j.is_object()) throw InputError(source, "governors." + name, "expected an object");
    if (!j.contains("runs")) throw InputError(source, prefix + "runs", "missing");
    for (const GovernorField& f : kFields) {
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

const GovernorSummary* CampaignSummary::Find(std::string_view governor) const {
  for (const GovernorSummary& g : governors)
    if (g.governor == governor) return &g;
  return nullptr;
}

std::span<const GovernorField> GovernorFields() { return kFields; }

std::string GovernorSummaryJson(const GovernorSummary& g) { return GovernorJson(g).dump(); }

std::string CampaignSummaryJson(const CampaignSummary& s) {
  json j;
  j["scenario"] = s.scenario;
  j["scenario_hash"] = s.scenario_hash;
  if (s.faults_hash) j["faults_hash"] = *s.faults_hash;
  j["seed"] = s.seed;
  j["runs"] = s.runs;
  j["drawn"] = s.drawn;
  j["rejected"] = s.rejected;
  json govs = json::object();
  for (const GovernorSummary& g : s.governors) govs[g.governor] = GovernorJson(g);
  j["governors"] = govs;
  j["results_sha256"] = s.results_sha256;
  return j.dump(2) + "\n";
}

CampaignSummary ParseCampaignSummary(const std::string& text, const std::string& source) {
  const json j = internal::ParseJsonObject(text, source);
  const Reader rd{source};
  CampaignSummary s;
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

CampaignSummary ReadCampaignSummary(const std::string& path) {
  return ParseCampaignSummary(ReadTextFile(path), path);
}

}  // namespace ltsg::io
