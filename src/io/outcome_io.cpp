// SPDX-License-Identifier: MIT
#include "io/outcome_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <limits>
#include <string_view>
#include <type_traits>

#include "io/json_read.hpp"
#include "ltsg/common/errors.hpp"

namespace ltsg::io::internal {
namespace {

using ojson = nlohmann::ordered_json;

// The outcome fields of the first record version (schema_version 1) and of results.h5 version
// 1. Frozen: a field added later is read as its default from older files.
constexpr std::array<std::string_view, 19> kFirstVersion = {"status",
                                                            "message",
                                                            "success",
                                                            "max_h1",
                                                            "max_h2_km_s2",
                                                            "max_h3_km_s",
                                                            "delta_v_km_s",
                                                            "dock_time_s",
                                                            "t_back_initial_s",
                                                            "final_distance_km",
                                                            "final_rel_speed_km_s",
                                                            "update_time_sum_s",
                                                            "update_time_mean_s",
                                                            "update_time_max_s",
                                                            "violations",
                                                            "active_updates",
                                                            "bisection_updates",
                                                            "predictions",
                                                            "prediction_steps"};

std::string Cell(double v) { return fmt::format("{}", v); }

}  // namespace

bool Selected(const sim::OutcomeField& f, const OutcomeSelection& s) {
  return (f.sinks & s.sink) != 0 && f.wall_clock == s.wall_clock;
}

bool InFirstVersion(const sim::OutcomeField& f) {
  return std::find(kFirstVersion.begin(), kFirstVersion.end(), f.name) != kFirstVersion.end();
}

void PutOutcome(ojson& j, const sim::MissionOutcome& o, const OutcomeSelection& s) {
  for (const sim::OutcomeField& f : sim::OutcomeFields()) {
    if (!Selected(f, s)) continue;
    const std::string key(f.name);
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(o.*m)>;
          const T& v = o.*m;
          if constexpr (std::is_same_v<T, std::optional<double>>) {
            j[key] = v ? ojson(*v) : ojson(nullptr);
          } else if constexpr (std::is_same_v<T, sim::MissionStatus>) {
            j[key] = sim::ToString(v);
          } else if constexpr (std::is_same_v<T, long>) {
            if (!s.omit_zero_counters || f.counter == nullptr || !f.counter->omit_when_zero ||
                v != 0)
              j[key] = v;
          } else {
            j[key] = v;
          }
        },
        f.member);
  }
}

void AppendOutcomeCsv(std::string& line, const sim::MissionOutcome& o, const OutcomeSelection& s) {
  for (const sim::OutcomeField& f : sim::OutcomeFields()) {
    if (!Selected(f, s)) continue;
    line += ',';
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(o.*m)>;
          const T& v = o.*m;
          if constexpr (std::is_same_v<T, std::optional<double>>) {
            if (v) line += Cell(*v);
          } else if constexpr (std::is_same_v<T, sim::MissionStatus>) {
            line += sim::ToString(v);
          } else if constexpr (std::is_same_v<T, bool>) {
            line += v ? '1' : '0';
          } else if constexpr (std::is_same_v<T, std::string>) {
            line += v;  // CSV text fields (the status) hold no comma or quote
          } else if constexpr (std::is_same_v<T, long>) {
            line += fmt::format("{}", v);
          } else {
            line += Cell(v);
          }
        },
        f.member);
  }
}

void AppendOutcomeCsvHeader(std::string& line, const OutcomeSelection& s) {
  for (const sim::OutcomeField& f : sim::OutcomeFields())
    if (Selected(f, s)) line += fmt::format(",{}", f.name);
}

void GetOutcome(const ojson& j,
                const std::string& source,
                const OutcomeSelection& s,
                sim::MissionOutcome* o) {
  constexpr long long kLongMax = std::numeric_limits<long>::max();
  for (const sim::OutcomeField& f : sim::OutcomeFields()) {
    if (!Selected(f, s)) continue;
    const std::string key(f.name);
    if (!j.contains(key)) {
      if (InFirstVersion(f)) throw InputError(source, key, "missing field");
      continue;  // written before the field existed: its default
    }
    const ojson& v = j[key];
    auto number = [&]() -> double {
      if (!v.is_number()) throw InputError(source, key, "expected a number, got " + v.dump());
      return v.get<double>();
    };
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(o->*m)>;
          T& out = o->*m;
          if constexpr (std::is_same_v<T, std::optional<double>>) {
            out = v.is_null() ? std::nullopt : std::optional<double>(number());
          } else if constexpr (std::is_same_v<T, double>) {
            out = number();
          } else if constexpr (std::is_same_v<T, long>) {
            out = static_cast<long>(JsonInteger(v, source, key, 0, kLongMax));
          } else if constexpr (std::is_same_v<T, bool>) {
            if (!v.is_boolean()) throw InputError(source, key, "expected a boolean");
            out = v.get<bool>();
          } else if constexpr (std::is_same_v<T, std::string>) {
            if (!v.is_string()) throw InputError(source, key, "expected a string");
            out = v.get<std::string>();
          } else {
            static_assert(std::is_same_v<T, sim::MissionStatus>);
            if (!v.is_string()) throw InputError(source, key, "expected a string");
            const std::optional<sim::MissionStatus> st =
                sim::ParseMissionStatus(v.get<std::string>());
            if (!st)
              throw InputError(source, key,
                               "unknown status " + v.dump() +
                                   " (success, infeasible_start, not_docked, violation, "
                                   "non_finite, hard_contact)");
            out = *st;
          }
        },
        f.member);
  }
}

}  // namespace ltsg::io::internal
