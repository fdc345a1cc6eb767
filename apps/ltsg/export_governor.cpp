// SPDX-License-Identifier: MIT
// ltsg export-governor: the scenario's governor as one governor file for flight code
// (docs/flight.md), and the footprint of each of its tables.
#include "ltsg/run/export_governor.hpp"

#include <fmt/core.h>

#include <cstdio>
#include <filesystem>
#include <string_view>

#include "commands.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/run/output_lock.hpp"
#include "ltsg/run/output_path.hpp"

namespace ltsg::apps {
namespace {

astro::TablePrecision PrecisionOf(const std::string& text, const char* flag) {
  if (text == "double") return astro::TablePrecision::kDouble;
  if (text == "single") return astro::TablePrecision::kSingle;
  throw InputError(flag, text, "must be double or single");
}

}  // namespace

Runner AddExportGovernorCommand(CLI::App& app) {
  struct Args {
    std::string scenario;
    std::string out;
    std::string governor = "tsg";
    std::string models;
    std::string ephemeris_precision = "double";
    std::string gains_precision = "double";
    double table_step_s = 0.0;
    std::string inference_isa = "best";
    std::vector<std::string> sets;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  app.add_option("scenario", args->scenario, "Scenario TOML file")->required();
  app.add_option("--out", args->out, "Governor file to write (e.g. gov.bin)")->required();
  app.add_option("--governor", args->governor, "tsg or ltsg (learned, hybrid)")
      ->capture_default_str();
  app.add_option("--models", args->models,
                 "Model directory of ltsg (default: learning.models_dir, else models/<scenario>)");
  app.add_option("--ephemeris-precision", args->ephemeris_precision,
                 "double (single is refused: measured unsafe, docs/flight.md)")
      ->capture_default_str();
  app.add_option("--gains-precision", args->gains_precision,
                 "double or single: how the gain table is held")
      ->capture_default_str();
  app.add_option("--table-step", args->table_step_s,
                 "Largest node spacing of both tables, s (default: controller.table_step_s)");
  app.add_option("--inference-isa", args->inference_isa,
                 "ltsg: best (the widest kernels the flight CPU has) or portable (the same "
                 "decisions on every target)")
      ->capture_default_str();
  app.add_option("--set", args->sets, "Override a scenario key: KEY=VALUE (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_flag("--quiet", args->quiet, "Print nothing on success");
  return [args]() {
    const config::Scenario scenario = io::LoadScenario(args->scenario, args->sets);
    run::ExportGovernorOptions o;
    o.governor = args->governor;
    o.models_dir = args->models;
    o.ephemeris_precision = PrecisionOf(args->ephemeris_precision, "--ephemeris-precision");
    // Measured (docs/flight.md, "Memory"): float32 holds the Chief to ~0.4 m, and against the true
    // Chief the plant violated a constraint at 1166 steps of 100 LEO runs.
    if (o.ephemeris_precision == astro::TablePrecision::kSingle)
      throw InputError("--ephemeris-precision", "single",
                       "a single-precision ephemeris is not safe: it holds the Chief to ~0.4 m "
                       "and the plant violated the constraints in LEO (docs/flight.md, "
                       "\"Memory\"); use --gains-precision single or --table-step instead");
    o.gains_precision = PrecisionOf(args->gains_precision, "--gains-precision");
    o.table_step_s = args->table_step_s;
    if (args->inference_isa != "best" && args->inference_isa != "portable")
      throw InputError("--inference-isa", args->inference_isa, "must be best or portable");
    o.portable_inference = args->inference_isa == "portable";
    const std::string out = run::ResolveOutput(args->out, "--out", run::OutputShape::kFile);
    const run::OutputLock lock(out, CommandLine());
    // Only a governor file is replaced (nothing else is overwritten without being asked).
    if (std::filesystem::exists(out) && io::ReadTextFile(out).rfind("LTSGGOV", 0) != 0)
      throw InputError(out, "--out",
                       "holds a file that is not a governor file; choose another --out");
    if (o.table_step_s != 0.0 && o.table_step_s != scenario.closed_loop.table_step_s)
      std::fprintf(stderr,
                   "ltsg: warning: --table-step %g s: the governor predicts on tables coarser than "
                   "the plant's; the TSG rides the constraints' boundary, so a plant on the exact "
                   "tables can exceed it by the interpolation error (LEO, 100 runs: x2 none, x4 "
                   "7 steps by 1e-10, x8 60 steps by 2e-8 of h1: docs/flight.md, \"Memory\")\n",
                   o.table_step_s);
    const run::ExportedGovernor g = run::ExportGovernor(scenario, o);
    const auto parent = std::filesystem::path(out).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    io::WriteFileAtomic(
        out, std::string_view(reinterpret_cast<const char*>(g.bytes.data()), g.bytes.size()));
    if (args->quiet) return 0;
    fmt::print("{}: {} governor, {} bytes, built in {:.2f} s -> {}\n", scenario.name, o.governor,
               g.bytes.size(), g.build_time_s, out);
    fmt::print("  {:<12} {:>12} {:>12}  {}\n", "table", "file bytes", "memory bytes", "contents");
    for (const flight::FootprintRow& r : g.footprint)
      fmt::print("  {:<12} {:>12} {:>12}  {}\n", r.table, r.file_bytes,
                 r.memory_bytes == 0 ? std::string("-") : std::to_string(r.memory_bytes), r.detail);
    return 0;
  };
}

}  // namespace ltsg::apps
