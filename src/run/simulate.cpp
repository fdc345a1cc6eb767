// SPDX-License-Identifier: MIT
#include "ltsg/run/simulate.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <fstream>

#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/oem.hpp"
#include "ltsg/io/results_file.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/sim/dispersion.hpp"

namespace ltsg::run {

bool IsSimulateOutput(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return true;
  if (!fs::is_directory(dir, ec)) return false;
  auto is_single = [](const fs::path& d) {
    std::error_code e;
    const fs::path m = d / "manifest.json";
    if (!fs::is_regular_file(m, e)) return false;
    std::ifstream in(m);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Simulate manifests say so; older ones are the only manifests with a scenario_source.
    return text.find("\"kind\": \"simulate\"") != std::string::npos ||
           (text.find("\"kind\"") == std::string::npos &&
            text.find("\"scenario_source\"") != std::string::npos);
  };
  if (is_single(dir)) return true;
  bool any = false;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name == "report.md" || name == "report.html" || name == "figures" || name == "results.h5")
      continue;
    if ((name == "tsg" || name == "ltsg" || name == "none") && is_single(e.path())) {
      any = true;
      continue;
    }
    return false;
  }
  return any || fs::is_empty(dir, ec);
}

void WriteSimulateOutputs(const std::string& dir,
                          const config::Scenario& sc,
                          std::uint64_t seed,
                          const std::string& command,
                          const std::vector<FlownMission>& flown) {
  io::StagingDir staging(dir);
  for (const auto& [label, r] : flown) {
    const std::string sub =
        flown.size() == 1 ? staging.path() : fmt::format("{}/{}", staging.path(), label.governor);
    std::filesystem::create_directories(sub);
    io::WriteFileAtomic(sub + "/trajectory.csv", io::TrajectoryCsv(r));
    if (label.governor == "tsg" || label.governor == "ltsg")
      io::WriteFileAtomic(sub + "/decisions.csv", io::DecisionsCsv(r));
    if (sc.epoch_value)
      io::WriteFileAtomic(sub + "/ephemeris.oem",
                          io::OemText(sc, label.governor, record::TableOf(r.trajectory)));
    io::WriteFileAtomic(sub + "/config.resolved.toml", sc.resolved_toml);
    io::WriteFileAtomic(sub + "/manifest.json", io::ManifestJson(sc, seed, command));
    io::WriteFileAtomic(sub + "/summary.json", io::MissionSummaryJson(sc, label, r));
  }
  io::ResultsInfo info;
  info.kind = "mission";
  info.scenario = sc.name;
  info.scenario_hash = sc.hash;
  info.seed = seed;
  info.runs = 1;
  for (const FlownMission& f : flown) info.governors.push_back(f.label.governor);
  info.retain = "full";
  info.mu_km3_s2 = sc.closed_loop.mu_km3_s2;
  info.epoch = sc.epoch;
  io::ResultsWriter h5(std::filesystem::path(staging.path()) / "results.h5", info);
  for (const auto& [label, r] : flown) {
    const record::TrajectoryTable t = record::TableOf(r.trajectory);
    h5.Add(record::RecordOfMission(sc.hash, label, r), &t);
  }
  h5.Commit();
  staging.Commit();
}

void CheckGovernorList(const std::vector<std::string>& governors) {
  if (governors.empty()) throw InputError("--governor", "", "no governor given");
  for (auto g = governors.begin(); g != governors.end(); ++g) {
    CheckGovernorName(*g);
    if (std::find(governors.begin(), g, *g) != g) throw InputError("--governor", *g, "given twice");
  }
}

std::vector<std::string> ParseGovernorList(const std::string& list) {
  std::vector<std::string> out;
  for (std::size_t p = 0; p <= list.size();) {
    const std::size_t q = std::min(list.find(',', p), list.size());
    out.push_back(list.substr(p, q - p));
    p = q + 1;
  }
  CheckGovernorList(out);
  return out;
}

namespace {

// The key of the start the file gave (README "The Deputy's start").
std::string StartKey(const config::Scenario& sc) {
  if (sc.start_form == "elements") return "deputy.elements";
  return "deputy.dr_" + sc.start_form + "_km";
}

}  // namespace

DeputyStart StartOf(const config::Scenario& sc,
                    const governor::ClosedLoopModel& model,
                    std::uint64_t seed,
                    std::optional<std::uint64_t> run_index) {
  if (run_index) {
    const sim::DispersedStart d = DispersedStartOf(sc, model, seed, *run_index);
    return {d.deputy_eci, d.draws};
  }
  const State deputy = sim::NominalStart(model, 0, sc.deputy_mean);
  const auto v = model.constraints().CheckState(model.ChiefAt(0), deputy);
  if (v != constraints::Violation::kNone) {
    throw InputError(
        sc.source, StartKey(sc),
        fmt::format("the nominal initial state violates {} at t = 0: {}", constraints::ToString(v),
                    model.constraints().DescribeGeometry(model.ChiefAt(0), deputy)));
  }
  return {deputy, 1};
}

std::vector<FlownMission> Simulate(const config::Scenario& sc,
                                   const ScenarioModel& scenario_model,
                                   const SimulateOptions& options,
                                   const learn::PredictorModel* predictor_model) {
  CheckGovernorList(options.governors);
  const governor::ClosedLoopModel& model = scenario_model.model();
  const DeputyStart start = StartOf(sc, model, options.seed, options.run_index);
  sim::MissionOptions mission = MissionOptionsOf(sc, options.seed, options.run_index.value_or(0));
  mission.record_trajectory = options.record_trajectory;
  std::vector<FlownMission> flown;
  for (const std::string& g : options.governors) {
    const GovernorInstance gov =
        MakeGovernor(g, sc, model, scenario_model.certificate(), predictor_model);
    sim::MissionResult r = gov.Fly(model, start.deputy_eci, mission);
    if (r.status == sim::MissionStatus::kInfeasibleStart)
      throw InputError(
          sc.source, options.run_index ? "dispersion" : StartKey(sc),
          fmt::format("{}: {}", r.message,
                      model.constraints().DescribeGeometry(model.ChiefAt(0), start.deputy_eci)));
    flown.push_back(
        {record::MissionLabel{g, options.seed, options.run_index, start.draws}, std::move(r)});
  }
  return flown;
}

}  // namespace ltsg::run
