// SPDX-License-Identifier: MIT
#include "ltsg/run/learn_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "learn_steps.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/campaign_summary.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/run/campaign.hpp"
#include "ltsg/run/dataset_generation.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/run/output_lock.hpp"
#include "ltsg/run/output_path.hpp"
#include "ltsg/run/train_predictor.hpp"

namespace ltsg::run {
namespace {

using namespace learn_steps;  // NOLINT(google-build-using-namespace): this command's steps

// The arguments a plan is bound to; a resumed job must give the same.
json Arguments(const config::Scenario& sc, const LearnOptions& o) {
  return json{{"scenario", sc.name},
              {"scenario_hash", sc.hash},
              {"config", ConfigIdentity(o.config)},
              {"budget_minutes", o.budget_minutes},
              {"trajectories", o.trajectories},
              {"max_epochs", o.max_epochs},
              {"eval_runs", o.eval_runs},
              {"seed", o.seed},
              {"eval_seed", o.eval_seed}};
}

std::string Report(const config::Scenario& sc,
                   const LearnOptions& o,
                   const config::TrainConfig& cfg,
                   const Plan& plan,
                   const std::string& out,
                   const fs::path& work,
                   const std::optional<record::CampaignSummary>& eval) {
  const json& sizes = plan.j["sizes"];
  std::string md = fmt::format("# ltsg learn: {}\n\n", fs::path(out).filename().string());
  md += fmt::format(
      "Scenario `{}` ({}, {}), budget {}, seed {}, {} job(s). Command: `{}`.\n\n", sc.name,
      sc.hash.substr(0, 12), sc.source,
      o.budget_minutes > 0.0 ? fmt::format("{:g} min", o.budget_minutes) : std::string("none"),
      o.seed, plan.j.value("jobs", o.jobs), plan.j.value("command", std::string()));
  if (eval) {
    const record::GovernorSummary* t = eval->Find("tsg");
    const record::GovernorSummary* l = eval->Find("ltsg");
    if (t != nullptr && l != nullptr) {
      const double speed =
          l->update_time_mean_s > 0.0 ? t->update_time_mean_s / l->update_time_mean_s : 0.0;
      md += fmt::format(
          "## What it achieved\n\nEvaluation campaign: {} runs of seed {} (starts not in the "
          "dataset), TSG and L-TSG from the same starts, the scenario's hybrid rule.\n\n",
          eval->runs, eval->seed);
      md += "| | TSG | L-TSG |\n|---|---|---|\n";
      md += fmt::format("| docked | {} / {} | {} / {} |\n", t->successes, t->runs, l->successes,
                        l->runs);
      md += fmt::format("| constraint violations | {} | {} |\n", t->violations_total,
                        l->violations_total);
      md += fmt::format("| bisections avoided | 0 % | {:.1f} % |\n", 100.0 * l->bisections_avoided);
      md += fmt::format("| proposals verified / rejected | - | {} / {} |\n",
                        l->totals.learned_verified, l->totals.learned_rejected);
      md += fmt::format("| mean delta-V (km/s) | {:.4f} | {:.4f} (ratio {}) |\n",
                        t->delta_v_mean_km_s, l->delta_v_mean_km_s,
                        Ratio(l->delta_v_mean_km_s, t->delta_v_mean_km_s));
      md += fmt::format("| mean update time (ms) | {:.3f} | {:.3f} ({:.2f}x faster) |\n\n",
                        1e3 * t->update_time_mean_s, 1e3 * l->update_time_mean_s, speed);
      md += fmt::format(
          "Results SHA-256 `{}` (timings excluded). Update times are wall clock "
          "on this machine, both governors in one campaign.\n\n",
          eval->results_sha256.substr(0, 16));
      if (l->violations_total > 0 || t->violations_total > 0)
        md += "**Constraint violations under the nominal plant: a bug, report it.**\n\n";
    }
  } else {
    md += "No evaluation campaign (--eval-runs 0).\n\n";
  }
  StepsTable t{plan, cfg};
  if (sizes.contains("probe_s_per_trajectory"))
    t.Row("probe", fmt::format("{} TSG trajectories on one core: {:.2f} s each, {:.0f} updates",
                               kProbeTrajectories, sizes["probe_s_per_trajectory"].get<double>(),
                               sizes["probe_samples_per_trajectory"].get<double>()));
  const int n = sizes.value("trajectories", 0);
  t.Row("dataset", fmt::format("{} TSG trajectories ({})", n,
                               sizes.value("trajectories_from", std::string())));
  t.Training("train-0", (work / "model-0").string(), "train_0_budget_s");
  t.Row("relabel-1", fmt::format("the {} starts flown by round 0's L-TSG, labelled by the TSG", n));
  t.Training("train-1", out, "train_1_budget_s");
  t.Row("evaluate", fmt::format("{} runs, TSG and L-TSG", o.eval_runs));
  return md + t.Close(o, n, work);
}

}  // namespace

LearnSummary LearnModel(const config::Scenario& sc, const LearnOptions& o) {
  const double t_start = Now();
  CheckLearnOptions(o);
  const std::string out = ResolveOutput(o.out, "--out", OutputShape::kDirectory);
  const fs::path work = ResolveOutput(out + ".learn", "--out", OutputShape::kDirectory);
  const OutputLock lock(work.string(), o.command.empty() ? "ltsg learn" : o.command);
  std::vector<std::string> inputs = {sc.source};
  if (!o.config.source.empty()) inputs.push_back(o.config.source);
  CheckInputsOutside(out, inputs, "--out");
  CheckInputsOutside(work.string(), inputs, "--out");
  Plan plan = StartOrResume(Arguments(sc, o), o, work, out);
  const double budget_s = 60.0 * o.budget_minutes;
  const int jobs = o.jobs;
  LearnSummary summary;
  auto interrupted = [&](const std::string& step) {
    summary.interrupted = true;
    summary.message =
        fmt::format("interrupted in step {}; rerun the same command with --resume", step);
    summary.seconds = plan.Elapsed();
    return summary;
  };
  auto flights = [&](const std::string& step) {
    return [&o, step](const Progress& p) {
      if (o.progress) o.progress(step, p);
    };
  };
  json& sizes = plan.j["sizes"];

  // Seconds per TSG trajectory on one core while every core flies: the probe's, else the
  // dataset's own; and the evaluation's expected wall time.
  const auto flight_s = [&] {
    if (sizes.contains("probe_s_per_trajectory"))
      return kParallelCost * sizes["probe_s_per_trajectory"].get<double>();
    return plan.j["steps"].value("dataset", 0.0) * jobs / sizes["trajectories"].get<int>();
  };
  const auto eval_s = [&] { return o.eval_runs * kEvalCost * flight_s() / jobs; };

  // Sizes: a probe of the flight cost, then the dataset size from the budget.
  if (o.trajectories == 0 && !sizes.contains("trajectories")) {
    const Probe p = FlyProbe(sc, o.seed);
    sizes["probe_s_per_trajectory"] = p.seconds_per_trajectory;
    sizes["probe_samples_per_trajectory"] = p.samples_per_trajectory;
    const double t = flight_s();
    const double n = kFlightShare * (budget_s - eval_s()) * jobs / ((1.0 + kRelabelCost) * t);
    const int trajectories = static_cast<int>(
        std::clamp(std::floor(n), double{kMinTrajectories}, double{kMaxTrajectories}));
    sizes["trajectories"] = trajectories;
    sizes["trajectories_from"] =
        fmt::format("from the budget: {:.2f} s per TSG trajectory", p.seconds_per_trajectory);
    plan.j["steps"]["probe"] = Now() - t_start;
    plan.Save();
    const double need_s = trajectories * (1.0 + kRelabelCost) * t / jobs + eval_s();
    if (o.say) {
      o.say(
          fmt::format("learn: a TSG trajectory takes {:.2f} s on one core: {} trajectories, "
                      "{} evaluation runs",
                      p.seconds_per_trajectory, trajectories, o.eval_runs));
      if (need_s > 0.8 * budget_s)
        o.say(
            fmt::format("learn: warning: the flights alone need about {:.1f} min of the {:g} "
                        "min budget; training gets little time (raise --budget-minutes, "
                        "lower --eval-runs)",
                        need_s / 60.0, o.budget_minutes));
    }
  } else if (o.trajectories > 0 && !sizes.contains("trajectories")) {
    sizes["trajectories"] = o.trajectories;
    sizes["trajectories_from"] = "--trajectories";
    plan.Save();
  }
  const int n = sizes["trajectories"].get<int>();

  // The N starts of the seed, flown by the TSG or (relabel_models) by that model's L-TSG.
  auto fly = [&](const fs::path& path, const std::string& relabel_models, const char* step) {
    return !GenerateDataset(sc, StepFlights(o, n, path, relabel_models), flights(step), o.cancel)
                .interrupted;
  };
  const fs::path dataset = work / "dataset.h5";
  if (!RunStep(&plan, "dataset", dataset, o, fmt::format("{} TSG trajectories", n),
               [&] { return fly(dataset, "", "dataset"); }))
    return interrupted("dataset");

  config::TrainConfig cfg = o.config;
  if (o.max_epochs > 0) cfg.options.max_epochs = o.max_epochs;
  auto allowance = [&](const char* key, int rounds_left, double flights_left_s) {
    return RoundAllowance(&plan, key, budget_s, rounds_left, flights_left_s);
  };
  auto train = [&](const std::vector<std::string>& data, const std::string& dir, int stride,
                   double budget, bool force) {
    TrainPredictorOptions t = RoundTraining(o, cfg, dir, stride, budget, force);
    t.data = data;
    return TrainPredictor(sc, t).outcome != TrainPredictorSummary::Outcome::kInterrupted;
  };
  const int stride = cfg.options.train_stride;
  const fs::path model0 = work / "model-0";
  const double budget0 =
      allowance("train_0_budget_s", 2, n * kRelabelCost * flight_s() / jobs + eval_s());
  if (!RunStep(&plan, "train-0", model0 / "model.json", o,
               fmt::format("round 0 on the TSG dataset{}",
                           budget0 > 0.0 ? fmt::format(", {:.0f} s allowance", budget0) : ""),
               [&] { return train({dataset.string()}, model0.string(), stride, budget0, false); }))
    return interrupted("train-0");

  const fs::path relabel = work / "relabel-1.h5";
  if (!RunStep(&plan, "relabel-1", relabel, o,
               fmt::format("the {} starts flown by round 0's L-TSG, labelled by the TSG", n),
               [&] { return fly(relabel, model0.string(), "relabel"); }))
    return interrupted("relabel-1");

  // Round 1 trains on the union with twice the stride: an epoch costs what one of round 0 did
  // (scripts/dagger.py, --epoch-budget round-0).
  const double budget1 = allowance("train_1_budget_s", 1, eval_s());
  if (!RunStep(
          &plan, "train-1", fs::path(out) / "model.json", o,
          fmt::format("round 1 on the TSG and relabelled datasets into {}{}", out,
                      budget1 > 0.0 ? fmt::format(", {:.0f} s allowance", budget1) : ""),
          [&] {
            return train({dataset.string(), relabel.string()}, out, 2 * stride, budget1, o.force);
          }))
    return interrupted("train-1");

  const fs::path campaign = work / "campaign";
  if (o.eval_runs > 0) {
    if (!RunStep(&plan, "evaluate", campaign / "summary.json", o,
                 fmt::format("{} runs of seed {}, TSG and L-TSG", o.eval_runs, o.eval_seed), [&] {
                   const CampaignOptions c = EvaluationCampaign(o, out, o.eval_runs, campaign);
                   return RunCampaign(sc, c, flights("evaluate"), o.cancel).complete;
                 }))
      return interrupted("evaluate");
    summary.evaluation = io::ReadCampaignSummary((campaign / "summary.json").string());
  }
  summary.report = Report(sc, o, cfg, plan, out, work, summary.evaluation);
  io::WriteFileAtomic((work / "learn.md").string(), summary.report);
  io::WriteFileAtomic((fs::path(out) / "learn.md").string(), summary.report);
  summary.seconds = plan.Elapsed();
  summary.message = fmt::format("{}: trained in {:.1f} min; report {}/learn.md", out,
                                summary.seconds / 60.0, out);
  if (summary.evaluation) {
    const record::GovernorSummary* t = summary.evaluation->Find("tsg");
    const record::GovernorSummary* l = summary.evaluation->Find("ltsg");
    if (t != nullptr && l != nullptr && l->update_time_mean_s > 0.0)
      summary.message += EvaluationLine(
          fmt::format("{} runs of seed {}", summary.evaluation->runs, summary.evaluation->seed),
          l->successes, l->runs, l->violations_total + t->violations_total, l->bisections_avoided,
          t->update_time_mean_s / l->update_time_mean_s,
          Ratio(l->delta_v_mean_km_s, t->delta_v_mean_km_s));
  }
  return summary;
}

}  // namespace ltsg::run
