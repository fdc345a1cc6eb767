// SPDX-License-Identifier: MIT
// ltsg simulate: one mission on the nominal or a dispersed initial state; prints a summary and
// writes summary.json, trajectory.csv, config.resolved.toml and manifest.json per governor and
// one results.h5 (all atomically, and only once the missions have run, so bad input never
// leaves a partial directory).
#include "ltsg/run/simulate.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/run/output_lock.hpp"
#include "ltsg/run/output_path.hpp"
#include "ltsg/sim/mission.hpp"
#include "printing.hpp"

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

}  // namespace

Runner AddSimulateCommand(CLI::App& app) {
  auto a = std::make_shared<Args>();
  app.add_option("scenario", a->scenario, "Scenario TOML file")->required();
  app.add_option("--governor", a->governor,
                 "Time-shift governor: tsg, ltsg (learned, hybrid), none (t_back = 0), the peer "
                 "mpc (fuel-optimal MPC, docs/peers.md), or a comma list (e.g. tsg,ltsg,mpc) to "
                 "fly each from the same start and compare")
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
    const config::Scenario sc = io::LoadScenario(a->scenario, a->sets);
    // The output belongs to this job from here, before the model is built (a second writer is
    // refused at once), and is replaced as a whole once every mission has flown: never a mix of
    // two runs, never a stale governor.
    const std::string base = run::ResolveOutput(
        out_option->count() > 0 ? a->out
                                : fmt::format("out/{}-{}", run::PathComponent(sc.name),
                                              run::PathComponent(a->governor)),
        "--out", run::OutputShape::kDirectory);
    const run::OutputLock lock(base, CommandLine());
    if (!run::IsSimulateOutput(base))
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

    run::WriteSimulateOutputs(base, sc, a->seed, CommandLine(), flown);
    for (const auto& [label, r] : flown) {
      if (!a->quiet)
        PrintMission(sc, a->seed, a->run_index, label.governor, r,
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
