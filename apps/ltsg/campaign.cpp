// SPDX-License-Identifier: MIT
// ltsg campaign / merge / rerun: Monte Carlo campaigns, sharded across processes (--shard I/M,
// SLURM arrays, GNU parallel) or Open MPI ranks (--mpi), resumable after any interruption.
#include "ltsg/run/campaign.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/campaign_summary.hpp"
#include "ltsg/io/output_path.hpp"
#include "ltsg/io/scenario_config.hpp"
#include "mpi_session.hpp"

namespace ltsg::apps {

namespace {

std::vector<std::string> SplitComma(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t c = s.find(',');; c = s.find(',', start)) {
    out.push_back(s.substr(start, c == std::string::npos ? std::string::npos : c - start));
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return out;
}

// The campaign's summary as a table, one column per governor (as simulate's comparison).
void PrintSummary(const std::string& dir) {
  const io::CampaignSummary s =
      io::ReadCampaignSummary((std::filesystem::path(dir) / "summary.json").string());
  fmt::print("\n{} runs of {} (seed {}), {} drawn, {} rejected by the feasibility filter\n  {:<28}",
             s.runs, s.scenario, s.seed, s.drawn, s.rejected, "");
  for (const io::GovernorSummary& g : s.governors) fmt::print("{:>22}", g.governor);
  fmt::print("\n");
  using G = io::GovernorSummary;
  auto row = [&](const std::string& name, auto value) {
    fmt::print("  {:<32}", name);
    for (const G& g : s.governors) fmt::print("{:>22}", value(g));
    fmt::print("\n");
  };
  auto ms = [](double v) { return fmt::format("{:.3f}", 1e3 * v); };
  // One row per percentile of `p`, in `format` after scaling by `scale`.
  auto percentile_rows = [&](const std::string& label, std::optional<io::Percentiles> G::*p,
                             auto format) {
    for (auto [name, q] :
         {std::pair{"p50", &io::Percentiles::p50}, std::pair{"p95", &io::Percentiles::p95},
          std::pair{"p99", &io::Percentiles::p99}, std::pair{"max", &io::Percentiles::max}})
      row(fmt::format(fmt::runtime(label), name),
          [&, q = q](const G& g) { return (g.*p) ? format((*(g.*p)).*q) : std::string("-"); });
  };
  row("successes", [](const G& g) { return fmt::format("{} / {}", g.successes, g.runs); });
  row("success rate, Wilson 95 %", [](const G& g) {
    return fmt::format("[{:.1f}, {:.1f}] %", 100.0 * g.success_rate_wilson95.first,
                       100.0 * g.success_rate_wilson95.second);
  });
  row("violations (steps)", [](const G& g) { return std::to_string(g.violations_total); });
  row("unverified updates", [](const G& g) { return std::to_string(g.totals.unverified_updates); });
  row("delta-V mean (km/s)", [](const G& g) { return fmt::format("{:.4f}", g.delta_v_mean_km_s); });
  auto km_s = [](double v) { return fmt::format("{:.4f}", v); };
  percentile_rows("delta-V {} (km/s)", &G::delta_v_km_s_percentiles, km_s);
  row("bisections avoided (%)",
      [](const G& g) { return fmt::format("{:.1f}", 100.0 * g.bisections_avoided); });
  row("update mean (ms)", [&](const G& g) { return ms(g.update_time_mean_s); });
  percentile_rows("update {} (ms)", &G::update_time_s_percentiles, ms);
  percentile_rows("worst update of a run {} (ms)", &G::update_time_max_s_percentiles, ms);
  fmt::print("  results_sha256 {}\n", s.results_sha256);
  fmt::print(
      "campaign written to {}/ (results.h5, runs.csv, failures.csv, summary.json, manifest.json)\n",
      dir);
}

}  // namespace

Runner AddCampaignCommand(CLI::App& app) {
  struct Args {
    std::string scenario, governors = "tsg", shard = "0/1", out, retain = "summary", models,
                          format = "h5";
    int runs = 100, jobs = 0;
    std::uint64_t seed = 1;
    bool resume = false, quiet = false, mpi = false;
    std::vector<std::string> sets;
  };
  auto a = std::make_shared<Args>();
  app.add_option("scenario", a->scenario, "Scenario TOML file")->required();
  app.add_option("--runs", a->runs, "Number of dispersed runs")
      ->check(IntegerIn<int>(1))
      ->capture_default_str();
  app.add_option("--governor", a->governors, "Comma-separated governors: tsg, ltsg, none")
      ->capture_default_str();
  app.add_option("--models", a->models,
                 "Model directory of ltsg (default: learning.models_dir, else models/<scenario>)");
  app.add_option("--jobs", a->jobs, "Worker threads (0: all cores)")
      ->check(IntegerIn<int>(0))
      ->capture_default_str();
  app.add_option("--seed", a->seed, "Master seed")
      ->check(IntegerIn<std::uint64_t>(0))
      ->capture_default_str();
  CLI::Option* shard_option =
      app.add_option("--shard", a->shard, "Run shard I of M (indices r with r % M == I)")
          ->capture_default_str();
  CLI::Option* out_option =
      app.add_option("--out", a->out, "Campaign directory (default out/campaign-<scenario>)");
  app.add_flag("--resume", a->resume, "Continue an interrupted campaign in --out");
  CLI::Option* retain_option =
      app.add_option("--retain", a->retain,
                     "Per-run files kept: none, summary, full (trajectories); when resuming, the "
                     "campaign's own")
          ->check(CLI::IsMember({"none", "summary", "full"}))
          ->capture_default_str();
  CLI::Option* format_option =
      app.add_option("--format", a->format,
                     "Where --retain full keeps trajectories: h5 (in results.h5) or csv (one "
                     "file per run); when resuming, the campaign's own")
          ->check(CLI::IsMember({"h5", "csv"}))
          ->capture_default_str();
  app.add_flag("--mpi", a->mpi, "Under mpirun: rank r runs shard r/P, rank 0 merges");
  app.add_flag("--quiet", a->quiet, "No progress output");
  app.add_option("--set", a->sets, "Override a scenario key: KEY=VALUE (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return [a, retain_option, format_option, shard_option, out_option]() -> int {
    const io::Scenario sc = io::LoadScenario(a->scenario, a->sets);
    run::CampaignOptions o;
    o.runs = a->runs;
    o.governors = SplitComma(a->governors);
    o.models_dir = a->models;
    o.jobs = a->jobs;
    o.seed = a->seed;
    o.resume = a->resume;
    if (retain_option->count() > 0)  // else the manifest's when resuming (never downgraded)
      o.retain = a->retain == "none"   ? io::Retain::kNone
                 : a->retain == "full" ? io::Retain::kFull
                                       : io::Retain::kSummary;
    if (format_option->count() > 0) o.format = io::ParseFormat(a->format);
    o.command = CommandLine();
    run::ParseShard(a->shard, &o.shard_index, &o.shard_count);
    const std::string out = io::ResolveOutput(
        out_option->count() > 0 ? a->out : "out/campaign-" + io::PathComponent(sc.name), "--out",
        io::OutputShape::kDirectory);
    o.out_dir = out;
    CheckNoShardWithMpi(a->mpi, shard_option->count() > 0, a->shard);
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    const MpiSession mpi(a->mpi);
    const int rank = mpi.rank(), size = mpi.size();
    if (mpi.active()) {
      o.shard_index = rank;
      o.shard_count = size;
      o.out_dir = fmt::format("{}/shard-{}-of-{}", out, rank, size);
    }
    Progress progress(a->mpi ? fmt::format("{} rank {}", sc.name, rank) : sc.name, a->quiet);
    const run::CampaignResult r = run::RunCampaign(sc, o, std::ref(progress), &g_cancel);
    int code = 0;
    if (r.interrupted) {
      fmt::print(
          stderr,
          "ltsg campaign: interrupted after {}/{} runs; records are safe: rerun with --resume\n",
          r.done, r.total);
      code = 130;
    }
    if (mpi.active()) {
      if (mpi.AllTrue(r.complete) && rank == 0) {
        std::vector<std::string> dirs;
        dirs.reserve(static_cast<std::size_t>(size));
        for (int i = 0; i < size; ++i)
          dirs.push_back(fmt::format("{}/shard-{}-of-{}", out, i, size));
        run::MergeCampaigns(dirs, out, /*force=*/true, CommandLine());  // this job's own directory
        if (!a->quiet) PrintSummary(out);
      }
      return code;
    }
    if (r.complete && !a->quiet) PrintSummary(o.out_dir);
    return code;
  };
}

Runner AddMergeCommand(CLI::App& app) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  app.add_option("dirs", *dirs, "Shard directories of one campaign")->required();
  auto force = std::make_shared<bool>(false);
  app.add_option("--out", *out, "Merged campaign directory")->required();
  app.add_flag("--force", *force,
               "Replace what --out holds (a campaign, a shard, other files) by the merge");
  return [dirs, out, force]() {
    run::MergeCampaigns(*dirs, *out, *force, CommandLine());
    PrintSummary(*out);
    return 0;
  };
}

Runner AddRerunCommand(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto k = std::make_shared<std::uint64_t>(0);
  app.add_option("dir", *dir, "Campaign directory")->required();
  app.add_option("--case", *k, "Run index to reproduce")
      ->check(IntegerIn<std::uint64_t>(0))
      ->required();
  app.add_option("--out", *out, "Write the re-flown trajectories and records here");
  return [dir, out, k]() {
    bool identical = false;
    const auto records = run::RerunCase(*dir, *k, *out, &identical);
    for (const auto& r : records) {
      fmt::print(
          "run {} ({}): {} ({}), violations {}, delta-V {:.6f} km/s, dock {}, trajectory {}\n",
          r.run_index, r.governor, r.success ? "success" : "failure", sim::ToString(r.status),
          r.violations, r.delta_v_km_s,
          r.dock_time_s ? fmt::format("{:.1f} s", *r.dock_time_s) : "never",
          r.trajectory_sha256.substr(0, 16));
    }
    fmt::print("{}\n", identical ? "reproduced bit for bit (timings excluded)"
                                 : "DIFFERS from the stored record");
    return identical ? 0 : 1;
  };
}

}  // namespace ltsg::apps
