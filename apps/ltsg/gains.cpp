// SPDX-License-Identifier: MIT
// ltsg gains: the DTLQ gain schedule over one period, for inspection.
#include <fmt/core.h>

#include <filesystem>

#include "commands.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/run/output_lock.hpp"
#include "ltsg/run/output_path.hpp"

namespace ltsg::apps {

Runner AddGainsCommand(CLI::App& app) {
  struct Args {
    std::string scenario;
    std::string out = "gains.csv";
    std::vector<std::string> sets;
  };
  auto args = std::make_shared<Args>();
  app.add_option("scenario", args->scenario, "Scenario TOML file")->required();
  app.add_option("--out", args->out, "Output CSV file")->capture_default_str();
  app.add_option("--set", args->sets, "Override a scenario key: KEY=VALUE (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return [args]() {
    const config::Scenario scenario = io::LoadScenario(args->scenario, args->sets);
    const std::string out = run::ResolveOutput(args->out, "--out", run::OutputShape::kFile);
    const run::OutputLock lock(out, CommandLine());
    // Only a gain table of ours is replaced (nothing is overwritten without being asked).
    if (std::filesystem::exists(out) &&
        io::ReadTextFile(out).rfind(io::kGainsCsvHeaderStart, 0) != 0)
      throw InputError(out, "--out",
                       "holds a file that is not an ltsg gain table; choose another --out");
    const governor::ClosedLoopModel model(scenario.chief, scenario.closed_loop);
    const auto parent = std::filesystem::path(out).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    io::WriteFileAtomic(out, io::GainsCsv(model));
    const auto& s = model.gains().summary();
    fmt::print(
        "{}: {} nodes every {:.6f} s, max DARE residual {:.2e}, max spectral radius {:.6f}, "
        "{:.3f} s -> {}\n",
        scenario.name, s.nodes, model.gains().node_step_s(), s.max_relative_residual,
        s.max_spectral_radius, s.time_s, out);
    return 0;
  };
}

}  // namespace ltsg::apps
