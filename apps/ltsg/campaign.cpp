// SPDX-License-Identifier: MIT
// ltsg campaign: Monte Carlo campaigns, sharded across processes (--shard I/M,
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
#include "ltsg/io/config_files.hpp"
#include "ltsg/run/output_path.hpp"
#include "mpi_session.hpp"
#include "printing.hpp"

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
  app.add_option("--governor", a->governors,
                 "Comma-separated governors: tsg, ltsg, none, mpc (the MPC peer)")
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
    const config::Scenario sc = io::LoadScenario(a->scenario, a->sets);
    run::CampaignOptions o;
    o.runs = a->runs;
    o.governors = SplitComma(a->governors);
    o.models_dir = a->models;
    o.jobs = a->jobs;
    o.seed = a->seed;
    o.resume = a->resume;
    if (retain_option->count() > 0)  // else the manifest's when resuming (never downgraded)
      o.retain = a->retain == "none"   ? run::Retain::kNone
                 : a->retain == "full" ? run::Retain::kFull
                                       : run::Retain::kSummary;
    if (format_option->count() > 0) o.format = run::ParseFormat(a->format);
    o.command = CommandLine();
    run::ParseShard(a->shard, &o.shard_index, &o.shard_count);
    const std::string out = run::ResolveOutput(
        out_option->count() > 0 ? a->out : "out/campaign-" + run::PathComponent(sc.name), "--out",
        run::OutputShape::kDirectory);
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
        if (!a->quiet) PrintCampaignSummary(out);
      }
      return code;
    }
    if (r.complete && !a->quiet) PrintCampaignSummary(o.out_dir);
    return code;
  };
}

}  // namespace ltsg::apps
