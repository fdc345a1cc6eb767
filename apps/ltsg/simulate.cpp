// SPDX-License-Identifier: MIT
// ltsg simulate: one mission on the nominal or a dispersed initial state; prints a summary and
// writes summary.json, trajectory.csv, config.resolved.toml and manifest.json per governor and
// one results.h5 (all atomically, and only once the missions have run, so bad input never
// leaves a partial directory).
#include "ltsg/run/simulate.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/io/output_lock.hpp"
#include "ltsg/io/output_path.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/io/results_file.hpp"
#include "ltsg/io/scenario_config.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::apps {
namespace {

struct Args {
  std::string scenario;
  std::string governor = "tsg";  // as given: "tsg", "ltsg", "none" or a comma list
  std::vector<std::string> governors;
  std::string models;
  std::uint64_t seed = 1;
  std::optional<std::uint64_t> run_index;
  std::string out;
  std::vector<std::string> sets;
  bool quiet = false;
  bool fail_on_failure = false;  // --fail-on-mission-failure: exit 6 unless every mission succeeded
};

void PrintSummary(const io::Scenario& sc,
                  const Args& a,
                  const std::string& gov,
                  const sim::MissionResult& r,
                  const std::string& out_dir) {
  const std::string start =
      a.run_index ? fmt::format("dispersed draw {} of seed {}", *a.run_index, a.seed) : "nominal";
  fmt::print("ltsg simulate: {} (governor {}, {} start)\n", sc.name, gov, start);
  fmt::print("  status           {} ({})\n", sim::ToString(r.status), r.message);
  if (gov != "none") {
    fmt::print("  assurance        {}\n",
               r.flagged()
                   ? fmt::format("FLAGGED: {} updates had no verified shift", r.unverified_updates)
                   : std::string("every shift flown was verified one horizon ahead"));
  }
  if (gov != "none") {
    fmt::print("  initial shift    {:.4f} s (closest point {:.4f} s at {:.3f} km)\n",
               r.t_back_initial_s, r.initial_shift.closest_shift_s,
               r.initial_shift.closest_distance_km);
  }
  fmt::print("  dock time        {}\n",
             r.dock_time_s ? fmt::format("{:.1f} s (t_back = 0)", *r.dock_time_s) : "never");
  fmt::print("  final state      {:.3e} km, {:.3e} km/s from the Chief\n", r.final_distance_km,
             r.final_rel_speed_km_s);
  auto max_or_dash = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.3e}", *v) : std::string("-");
  };
  fmt::print("  violations       {} (max h1 {}, h2 {} km/s^2, h3 {} km/s)\n", r.violations,
             max_or_dash(r.max_h1), max_or_dash(r.max_h2_km_s2), max_or_dash(r.max_h3_km_s));
  fmt::print("  delta-V          {:.4f} km/s\n", r.delta_v_km_s);
  if (r.active_updates > 0) {
    fmt::print("  active updates   {} (bisection {}, avoided {:.1f} %)\n", r.active_updates,
               r.bisection_updates, 100.0 * r.bisections_avoided());
    fmt::print("  predictions      {} ({:.2f} per update, {:.1f} steps each)\n", r.predictions,
               static_cast<double>(r.predictions) / static_cast<double>(r.active_updates),
               r.predictions
                   ? static_cast<double>(r.prediction_steps) / static_cast<double>(r.predictions)
                   : 0.0);
    const long rejected = r.predictions - r.accepted_predictions;
    const double accepted = std::max<double>(1.0, static_cast<double>(r.accepted_predictions));
    fmt::print(
        "  verification     {}: {} accepted ({:.0f} steps each, saturated for {:.0f}, {} "
        "certified early), {} rejected ({:.0f} steps each)\n",
        governor::ToString(sc.tsg.verification), r.accepted_predictions,
        static_cast<double>(r.accepted_steps) / accepted,
        static_cast<double>(r.accepted_saturated_steps) / accepted, r.certified_predictions,
        rejected,
        rejected ? static_cast<double>(r.rejected_steps) / static_cast<double>(rejected) : 0.0);
    fmt::print("  update time      mean {:.3f} ms, max {:.3f} ms (largest update {} steps)\n",
               1e3 * r.update_time_mean_s, 1e3 * r.update_time_max_s, r.update_steps_max);
    fmt::print(
        "  kept shifts      verified one horizon ahead by {} steps of extension; {} "
        "updates at t_back = 0 kept it verified\n",
        r.extension_steps, r.maintenance_updates);
    if (gov == "ltsg") {
      fmt::print(
          "  learned shifts   {} verified, {} rejected, {} unchanged, {} held (window "
          "filling); initial shift {}\n",
          r.learned_verified, r.learned_rejected, r.learned_unchanged, r.learned_held,
          r.initial_shift.learned ? "predicted" : "searched");
      if (r.extrapolated_verified + r.extrapolated_rejected > 0) {
        fmt::print("  extrapolated     {} verified, {} rejected\n", r.extrapolated_verified,
                   r.extrapolated_rejected);
      }
      const double n = static_cast<double>(r.active_updates);
      fmt::print(
          "  time per update  inference {:.3f} ms, verification {:.3f} ms, bisection "
          "{:.3f} ms\n",
          1e3 * r.inference_time_sum_s / n, 1e3 * r.verification_time_sum_s / n,
          1e3 * r.bisection_time_sum_s / n);
    }
  }
  if (sc.tsg.max_prediction_steps > 0) {
    fmt::print(
        "  budget           {} prediction steps per update: {} updates ran out and kept the "
        "best shift verified so far\n",
        sc.tsg.max_prediction_steps, r.budget_limited_updates);
  }
  if (r.unverified_updates > 0) {
    fmt::print("  NO VERIFIED SHIFT {} updates flagged, the first at t = {:.1f} s{}\n",
               r.unverified_updates, r.first_unverified_time_s.value_or(0.0),
               r.predicted_violation_time_s
                   ? fmt::format(" (violation predicted at t = {:.1f} s, {:.1f} s ahead)",
                                 *r.predicted_violation_time_s,
                                 *r.predicted_violation_time_s - *r.first_unverified_time_s)
                   : std::string());
  }
  if (r.post_capture_violations > 0) {
    fmt::print("  after capture    {} steps would violate h1/h3 (the vehicles are docked)\n",
               r.post_capture_violations);
  }
  if (r.reanchors > 0) {
    fmt::print("  re-anchoring     {} times, {:.3f} ms in total, model phase moved by up to {} s\n",
               r.reanchors, 1e3 * r.reanchor_time_s,
               static_cast<double>(r.reanchor_max_offset_steps) * sc.closed_loop.dt_s);
  }
  fmt::print("  outputs          {}/\n", out_dir);
}

// True when `dir` may be replaced by a new simulate output: absent, empty, or written by
// `ltsg simulate` itself (one governor, or a comparison with one subdirectory per governor, and
// the report of either). Anything else (a campaign, a user's files) is refused.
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

// Side-by-side table of the governors flown from the same start.
void PrintComparison(const std::vector<run::FlownMission>& flown) {
  fmt::print("\ncomparison (same initial state)\n  {:<26}", "");
  for (const auto& f : flown) fmt::print("{:>14}", f.label.governor);
  fmt::print("\n");
  auto row = [&](const char* name, auto value) {
    fmt::print("  {:<26}", name);
    for (const auto& f : flown) fmt::print("{:>14}", value(f.result));
    fmt::print("\n");
  };
  using R = sim::MissionResult;
  row("status", [](const R& r) { return std::string(sim::ToString(r.status)); });
  row("violations", [](const R& r) { return std::to_string(r.violations); });
  row("unverified updates", [](const R& r) { return std::to_string(r.unverified_updates); });
  row("dock time (s)",
      [](const R& r) { return r.dock_time_s ? fmt::format("{:.1f}", *r.dock_time_s) : "never"; });
  row("delta-V (km/s)", [](const R& r) { return fmt::format("{:.4f}", r.delta_v_km_s); });
  row("active updates", [](const R& r) { return std::to_string(r.active_updates); });
  row("bisection updates", [](const R& r) { return std::to_string(r.bisection_updates); });
  row("bisections avoided (%)",
      [](const R& r) { return fmt::format("{:.1f}", 100.0 * r.bisections_avoided()); });
  row("predictions", [](const R& r) { return std::to_string(r.predictions); });
  row("update mean (ms)",
      [](const R& r) { return fmt::format("{:.3f}", 1e3 * r.update_time_mean_s); });
  row("update max (ms)",
      [](const R& r) { return fmt::format("{:.3f}", 1e3 * r.update_time_max_s); });
}

}  // namespace

Runner AddSimulateCommand(CLI::App& app) {
  auto a = std::make_shared<Args>();
  app.add_option("scenario", a->scenario, "Scenario TOML file")->required();
  app.add_option("--governor", a->governor,
                 "Time-shift governor: tsg, ltsg (learned, hybrid), none (t_back = 0), or a "
                 "comma list (e.g. ltsg,tsg) to fly each from the same start and compare")
      ->capture_default_str();
  app.add_option("--models", a->models,
                 "Model directory of ltsg (default: learning.models_dir, else models/<scenario>)");
  app.add_option("--seed", a->seed, "Master seed of the dispersion")
      ->check(IntegerIn<std::uint64_t>(0))
      ->capture_default_str();
  app.add_option("--run-index", a->run_index,
                 "Fly dispersed draw K of the seed instead of the nominal state")
      ->check(IntegerIn<std::uint64_t>(0));
  CLI::Option* out_option =
      app.add_option("--out", a->out, "Output directory (default out/<scenario>-<governor>)");
  app.add_option("--set", a->sets, "Override a scenario key: KEY=VALUE (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_flag("--quiet", a->quiet, "Print nothing on success");
  app.add_flag("--fail-on-mission-failure", a->fail_on_failure,
               "Exit 6 when a mission flown did not succeed (not docked, a violation, a non-finite "
               "state); the outputs are written first");
  return [a, out_option]() {
    a->governors = run::ParseGovernorList(a->governor);
    const io::Scenario sc = io::LoadScenario(a->scenario, a->sets);
    // The output belongs to this job from here, before the model is built (a second writer is
    // refused at once), and is replaced as a whole once every mission has flown: never a mix of
    // two runs, never a stale governor.
    const std::string base = io::ResolveOutput(
        out_option->count() > 0
            ? a->out
            : fmt::format("out/{}-{}", io::PathComponent(sc.name), io::PathComponent(a->governor)),
        "--out", io::OutputShape::kDirectory);
    const io::OutputLock lock(base, CommandLine());
    if (!IsSimulateOutput(base))
      throw InputError(base, "--out",
                       "holds other content than an ltsg simulate output (a campaign, or files "
                       "of yours); choose another --out");
    const run::ScenarioModel model(sc);
    const std::optional<learn::PredictorModel> pm =
        run::PredictorModelFor(a->governors, sc, a->models);
    run::SimulateOptions options;
    options.governors = a->governors;
    options.seed = a->seed;
    options.run_index = a->run_index;
    const std::vector<run::FlownMission> flown =
        run::Simulate(sc, model, options, pm ? &*pm : nullptr);

    io::StagingDir staging(base);
    for (const auto& [label, r] : flown) {
      const std::string dir =
          flown.size() == 1 ? staging.path() : fmt::format("{}/{}", staging.path(), label.governor);
      std::filesystem::create_directories(dir);
      io::WriteFileAtomic(dir + "/trajectory.csv", io::TrajectoryCsv(r));
      io::WriteFileAtomic(dir + "/config.resolved.toml", sc.resolved_toml);
      io::WriteFileAtomic(dir + "/manifest.json", io::ManifestJson(sc, a->seed, CommandLine()));
      io::WriteFileAtomic(dir + "/summary.json", io::MissionSummaryJson(sc, label, r));
    }
    io::ResultsInfo info;
    info.kind = "mission";
    info.scenario = sc.name;
    info.scenario_hash = sc.hash;
    info.seed = a->seed;
    info.runs = 1;
    info.governors = a->governors;
    info.retain = "full";
    info.mu_km3_s2 = sc.closed_loop.mu_km3_s2;
    io::ResultsWriter h5(std::filesystem::path(staging.path()) / "results.h5", info);
    for (const auto& [label, r] : flown) {
      const io::TrajectoryTable t = io::TableOf(r.trajectory);
      h5.Add(io::RecordOfMission(sc.hash, label, r), &t);
    }
    h5.Commit();
    staging.Commit();
    for (const auto& [label, r] : flown) {
      if (!a->quiet)
        PrintSummary(sc, *a, label.governor, r,
                     flown.size() == 1 ? base : fmt::format("{}/{}", base, label.governor));
    }
    if (!a->quiet && flown.size() > 1) PrintComparison(flown);
    const bool all_succeeded = std::all_of(flown.begin(), flown.end(), [](const auto& f) {
      return f.result.status == sim::MissionStatus::kSuccess;
    });
    return a->fail_on_failure && !all_succeeded ? static_cast<int>(ExitCode::kMissionFailed) : 0;
  };
}

}  // namespace ltsg::apps
