// SPDX-License-Identifier: MIT
#include "ltsg/io/results.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/json_read.hpp"
#include "io/outcome_io.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/results_file.hpp"
#include "ltsg/learn/eigen_net.hpp"

namespace ltsg::io {
namespace {

using json = nlohmann::ordered_json;

json StateJson(const State& x) {
  json a = json::array();
  for (int i = 0; i < 6; ++i) a.push_back(x[i]);
  return a;
}

bool ParseRow(const std::string& line, double* v) {
  const char* p = line.data();
  const char* end = p + line.size();
  for (int c = 0; c < record::kTrajectoryColumns; ++c) {
    if (end - p >= 3 && p[0] == 'n' && p[1] == 'a' && p[2] == 'n') {
      v[c] = std::nan("");
      p += 3;
    } else {
      const auto r = std::from_chars(p, end, v[c]);
      if (r.ec != std::errc()) return false;
      p = r.ptr;
    }
    if (c + 1 < record::kTrajectoryColumns) {
      if (p == end || *p != ',') return false;
      ++p;
    }
  }
  return p == end;
}

}  // namespace

record::TrajectoryTable ReadTrajectoryCsv(const std::string& path) {
  std::ifstream file(path);
  if (!file)
    throw InputError(path, "", "cannot be opened (was the campaign run with --retain full?)");
  std::string line;
  std::getline(file, line);  // header
  if (line.rfind("t_s,chief_x_km", 0) != 0)
    throw InputError(path, "header", "not a trajectory CSV");
  record::TrajectoryTable t;
  double v[record::kTrajectoryColumns];
  for (long n = 2; std::getline(file, line); ++n) {
    if (!ParseRow(line, v)) throw InputError(path, fmt::format("line {}", n), "malformed row");
    t.values.insert(t.values.end(), v, v + record::kTrajectoryColumns);
  }
  return t;
}

std::string MissionSummaryJson(const config::Scenario& scenario,
                               const record::MissionLabel& label,
                               const sim::MissionResult& r) {
  json j;
  j["scenario"] = scenario.name;
  j["scenario_hash"] = scenario.hash;
  if (!scenario.epoch.empty()) j["epoch"] = scenario.epoch;
  j["governor"] = label.governor;
  j["seed"] = label.seed;
  j["run_index"] = label.run_index ? json(*label.run_index) : json(nullptr);
  internal::PutOutcome(j, r, {sim::kInSummary, false});
  internal::PutOutcome(j, r, {sim::kInSummary, true});
  j["rejected_predictions"] = r.predictions - r.accepted_predictions;
  j["bisections_avoided"] = r.bisections_avoided();
  j["assurance"] = r.flagged() ? "flagged" : "verified";
  j["max_prediction_steps"] = scenario.tsg.max_prediction_steps;
  j["learned"] = {{"initial_shift_predicted", r.initial_shift.learned},
                  {"inference_precision", learn::ToString(scenario.inference.precision)},
                  {"inference_isa", learn::ToString(scenario.inference.isa)}};
  j["time_breakdown_s"] = {{"inference", r.inference_time_sum_s},
                           {"verification", r.verification_time_sum_s},
                           {"bisection", r.bisection_time_sum_s}};
  j["dispersion_draws"] = label.draws;
  j["initial_state_eci"] = StateJson(r.initial_deputy);
  j["initial_shift"] = {{"feasible", r.initial_shift.feasible},
                        {"docked", r.initial_shift.docked},
                        {"message", r.initial_shift.message},
                        {"t_back_s", r.initial_shift.t_back_s},
                        {"closest_shift_s", r.initial_shift.closest_shift_s},
                        {"closest_distance_km", r.initial_shift.closest_distance_km},
                        {"predictions", r.initial_shift.predictions},
                        {"time_s", r.initial_shift.time_s}};
  return j.dump(2) + "\n";
}

std::string TrajectoryCsv(const sim::MissionResult& r) {
  return TrajectoryCsv(record::TableOf(r.trajectory));
}

std::string DecisionsCsv(const sim::MissionResult& r) {
  std::string out =
      "step,t_back_s,termination,learned,bisection,unverified,budget_limited,"
      "predictions,steps\n";
  char line[256];
  const governor::InitialShiftSummary& i = r.initial_shift;
  std::snprintf(line, sizeof line, "0,%.17g,initial,%s,0,%d,0,%d,%ld\n", i.t_back_s,
                i.learned ? "verified" : "not_used", i.unverified ? 1 : 0, i.predictions, i.steps);
  out += line;
  for (const governor::UpdateSummary& u : r.updates) {
    std::snprintf(line, sizeof line, "%ld,%.17g,%s,%s,%d,%d,%d,%d,%ld\n", u.step, u.t_back_s,
                  governor::ToString(u.termination), governor::ToString(u.learned),
                  u.ran_bisection ? 1 : 0, u.unverified ? 1 : 0, u.budget_limited ? 1 : 0,
                  u.predictions, u.steps);
    out += line;
  }
  return out;
}

std::string TrajectoryCsv(const record::TrajectoryTable& table) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "{}\n", fmt::join(record::CsvColumnNames(), ","));
  for (std::size_t i = 0; i < table.rows(); ++i) {
    const double* row = table.row(i);
    for (int c = 0; c < record::kTrajectoryColumns; ++c) {
      if (c > 0) out.push_back(',');
      if (std::isnan(row[c])) {
        fmt::format_to(std::back_inserter(out), "nan");
      } else {
        fmt::format_to(std::back_inserter(out), "{}", row[c]);
      }
    }
    out.push_back('\n');
  }
  return fmt::to_string(out);
}

std::string ManifestJson(const config::Scenario& scenario,
                         std::uint64_t seed,
                         const std::string& command) {
  json j = json::parse(ProgramIdentityJson());
  j["kind"] = "simulate";
  j["scenario"] = scenario.name;
  j["scenario_source"] = scenario.source;
  j["scenario_hash"] = scenario.hash;
  if (!scenario.epoch.empty()) j["epoch"] = scenario.epoch;
  j["seed"] = seed;
  j["command"] = command;
  return j.dump(2) + "\n";
}

std::string GainsCsv(const governor::ClosedLoopModel& model) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "phase_s");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 6; ++j) fmt::format_to(std::back_inserter(out), ",K{}{}", i, j);
  out.push_back('\n');
  const control::GainSchedule& g = model.gains();
  for (int n = 0; n < g.size(); ++n) {
    fmt::format_to(std::back_inserter(out), "{}", n * g.node_step_s());
    const GainMatrix& K = g.NodeGain(n);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 6; ++j) fmt::format_to(std::back_inserter(out), ",{}", K(i, j));
    out.push_back('\n');
  }
  return fmt::to_string(out);
}

MissionSummary ReadMissionSummary(const std::string& path) {
  const std::string text = ReadTextFile(path);
  const json j = internal::ParseJsonObject(text, path);
  MissionSummary s;
  s.text = text;
  auto str = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_string()) throw InputError(path, key, "expected a string");
    return j[key].get<std::string>();
  };
  s.scenario = str("scenario");
  s.scenario_hash = str("scenario_hash");
  s.label.governor = str("governor");
  auto index = [&](const char* key) -> std::uint64_t {
    if (!j[key].is_number_unsigned())
      throw InputError(path, key, "expected a non-negative integer, got " + j[key].dump());
    return j[key].get<std::uint64_t>();
  };
  if (j.contains("seed")) s.label.seed = index("seed");
  if (j.contains("run_index") && !j["run_index"].is_null()) s.label.run_index = index("run_index");
  internal::GetOutcome(j, path, {sim::kInSummary, false}, &s.outcome);
  internal::GetOutcome(j, path, {sim::kInSummary, true}, &s.outcome);
  if (j.contains("time_breakdown_s") && j["time_breakdown_s"].is_object()) {
    const json& t = j["time_breakdown_s"];
    for (auto [key, out] : {std::pair{"inference", &s.outcome.inference_time_sum_s},
                            std::pair{"verification", &s.outcome.verification_time_sum_s},
                            std::pair{"bisection", &s.outcome.bisection_time_sum_s}}) {
      if (!t.contains(key)) continue;
      if (!t[key].is_number())
        throw InputError(path, std::string("time_breakdown_s.") + key, "expected a number");
      *out = t[key].get<double>();
    }
  }
  if (j.contains("learned") && j["learned"].is_object() &&
      j["learned"].contains("inference_precision")) {
    s.inference_precision = j["learned"].value("inference_precision", "");
    s.inference_isa = j["learned"].value("inference_isa", "");
  }
  return s;
}

}  // namespace ltsg::io
