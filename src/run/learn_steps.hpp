// SPDX-License-Identifier: MIT
// The steps of `ltsg learn` shared by a scenario's model and a family's (learn_model.cpp,
// learn_family.cpp): the plan in <out>.learn/plan.json, one resumable step, the probe that sizes
// the job, and the report's pieces. Internal to the run module.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "json_file.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/run/campaign.hpp"
#include "ltsg/run/dataset_generation.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/run/learn_model.hpp"
#include "ltsg/run/output_path.hpp"
#include "ltsg/run/train_predictor.hpp"

namespace ltsg::run::learn_steps {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

constexpr int kPlanSchema = 1;
// Sizing (docs/learning.md, "Your own model in one command"), measured on the LEO orbits: a
// TSG trajectory costs 1.3x the probe's when every core flies; a relabelled one (the L-TSG's
// flight and the TSG's answer at each update) 2.7x a TSG one; an evaluation run pair 1.6x.
constexpr double kParallelCost = 1.3;  // probe trajectories per dataset trajectory
constexpr double kRelabelCost = 2.7;   // TSG trajectories
constexpr double kEvalCost = 1.6;      // TSG trajectories per run (TSG + L-TSG)
constexpr double kFlightShare = 0.3;   // of the budget left after the evaluation
constexpr int kMinTrajectories = 20;
constexpr int kMaxTrajectories = 500;  // the shipped models' datasets
constexpr int kProbeTrajectories = 2;

// The options every job checks before it touches a file.
inline void CheckLearnOptions(const LearnOptions& o) {
  if (!(o.budget_minutes >= 0.0) || !std::isfinite(o.budget_minutes))
    throw InputError("--budget-minutes", fmt::format("{}", o.budget_minutes),
                     "must be finite and >= 0");
  if (o.budget_minutes == 0.0 && o.trajectories == 0)
    throw InputError("--trajectories", "0",
                     "without a budget (--budget-minutes 0) the dataset size must be given");
  if (o.trajectories < 0) throw InputError("--trajectories", "", "must be >= 0");
  if (o.eval_runs < 0) throw InputError("--eval-runs", "", "must be >= 0");
  if (o.max_epochs < 0) throw InputError("--max-epochs", "", "must be >= 0");
  if (o.jobs < 1) throw InputError("--jobs", "", "must be >= 1");
}

inline double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Every value of a training configuration that changes a model, as text: what the plan binds.
inline std::string ConfigIdentity(const config::TrainConfig& c) {
  const learn::TrainOptions& o = c.options;
  std::string s = fmt::format(
      "features={} label={} architecture={} precision={} max_epochs={} patience={} seed={} "
      "train_stride={} validation_stride={} verify_windows={}",
      learn::ToString(c.features), learn::ToString(c.label), learn::ToString(o.architecture),
      learn::ToString(o.precision), o.max_epochs, o.patience, o.seed, o.train_stride,
      o.validation_stride, c.verify_windows);
  for (const learn::HyperParams& h : c.hyper)
    s += fmt::format(" h={},dropout={},batch={},lr={},eta={}", h.hidden, h.dropout, h.batch,
                     h.learning_rate, h.eta);
  return s;
}

// The job's plan (<out>.learn/plan.json): the arguments it was started with, the sizes chosen
// from the budget, and the wall time of each finished step (summed over runs).
struct Plan {
  fs::path path;
  json j;
  void Save() const { io::WriteFileAtomic(path.string(), j.dump(1) + "\n"); }
  bool Done(const std::string& step) const { return j["steps"].contains(step); }
  double Elapsed() const {
    double s = 0.0;
    for (const auto& [k, v] : j["steps"].items()) s += v.get<double>();
    return s + j.value("unfinished_s", 0.0);
  }
};

inline Plan StartOrResume(const json& args,
                          const LearnOptions& o,
                          const fs::path& work,
                          const std::string& out) {
  Plan plan{work / "plan.json", {}};
  const bool have_plan = fs::exists(plan.path);
  if (have_plan && o.resume && !o.force) {
    plan.j = internal::ReadJsonFile(plan.path);
    if (plan.j.value("schema", 0) != kPlanSchema || !plan.j.contains("arguments") ||
        !plan.j.contains("steps"))
      throw InputError(plan.path.string(), "schema",
                       fmt::format("not a plan of this ltsg learn (schema {})", kPlanSchema));
    for (const auto& [key, want] : args.items()) {
      const json& had = plan.j["arguments"].value(key, json());
      if (had != want)
        throw InputError(plan.path.string(), "arguments." + key,
                         fmt::format("the job was started with {} = {}, this command gives {}: "
                                     "rerun with the same arguments, or pass --force to start "
                                     "over",
                                     key, had.dump(), want.dump()));
    }
    return plan;
  }
  if (have_plan && !o.force)
    throw InputError(work.string(), "--out",
                     "holds an unfinished or finished ltsg learn job (plan.json): rerun with "
                     "--resume to continue it, or --force to start over");
  if (!have_plan && !o.force && !AbsentOrEmpty(work.string()))
    throw InputError(work.string(), "--out",
                     "holds files and no plan.json (not the work of ltsg learn); remove it or "
                     "pass --force to replace it");
  if (!o.force && !AbsentOrEmpty(out))
    throw InputError(out, "--out",
                     "already holds files: ltsg learn writes a model there; pass --force to "
                     "replace it, or choose another --out");
  if (o.resume && !have_plan && o.say)
    o.say(fmt::format("learn: no plan.json in {}: starting the job", work.string()));
  if (fs::exists(work)) fs::remove_all(work);
  fs::create_directories(work);
  plan.j = json{{"schema", kPlanSchema}, {"command", o.command},    {"arguments", args},
                {"jobs", o.jobs},        {"sizes", json::object()}, {"steps", json::object()}};
  plan.Save();
  return plan;
}

// One step: skipped when the plan has it and its output exists; else run, and its wall time
// added to the plan (also when interrupted, so that the budget counts every run).
template <typename F>
bool RunStep(Plan* plan,
             const std::string& step,
             const fs::path& output,
             const LearnOptions& o,
             const std::string& what,
             F&& body) {
  if (plan->Done(step) && fs::exists(output)) {
    if (o.say) o.say(fmt::format("learn: {} done earlier ({})", step, output.string()));
    return true;
  }
  if (o.say) o.say(fmt::format("learn: {}: {}", step, what));
  const double t0 = Now();
  bool finished = false;
  const auto record = [&] {
    json& total = finished ? plan->j["steps"][step] : plan->j["unfinished_s"];
    total = total.is_number() ? total.get<double>() + (Now() - t0) : Now() - t0;
    plan->Save();
  };
  try {
    finished = body();
  } catch (...) {
    record();
    throw;
  }
  record();
  return finished;
}

struct Probe {
  double seconds_per_trajectory = 0.0;
  double samples_per_trajectory = 0.0;
};

// Flies the first trajectories of the dataset once, on one core, to size the job.
inline Probe FlyProbe(const config::Scenario& sc, std::uint64_t seed) {
  const ScenarioModel flight(sc);
  Probe p;
  const double t0 = Now();
  for (int i = 0; i < kProbeTrajectories; ++i)
    p.samples_per_trajectory += static_cast<double>(
        SampleTrajectory(sc, flight.model(), flight.certificate(), seed, i).time_s.size());
  p.seconds_per_trajectory = (Now() - t0) / kProbeTrajectories;
  p.samples_per_trajectory /= kProbeTrajectories;
  return p;
}

// "far 37 of 80 (time)" per phase of a model directory: epochs run, and why it stopped.
inline std::string Epochs(const std::string& dir, int max_epochs, int patience, bool* cut) {
  const learn::PredictorModel m = io::ReadModel(dir, nullptr);
  std::string s;
  for (const learn::PhaseModel& p : m.phases) {
    const int run = p.metrics.epochs_run, best = p.metrics.best_epoch;
    const char* why = run >= max_epochs        ? "all"
                      : run - best >= patience ? "early stop"
                                               : "time allowance";
    *cut = *cut || (run < max_epochs && run - best < patience);
    s += fmt::format("{}{} {}/{} ({}, best {})", s.empty() ? "" : ", ",
                     learn::ToString(p.spec.kind), run, max_epochs, why, best);
  }
  return s;
}

inline std::string Ratio(double num, double den) {
  return den > 0.0 ? fmt::format("{:.3f}", num / den) : std::string("-");
}

// A round's wall-time allowance, s (0 without a budget): the time left once the flights still to
// come and a margin per round are paid, split evenly over the rounds still to train; recorded in
// the plan's sizes, so that a resumed training keeps it.
inline double RoundAllowance(
    Plan* plan, const char* key, double budget_s, int rounds_left, double flights_left_s) {
  if (budget_s <= 0.0) return 0.0;
  json& sizes = plan->j["sizes"];
  if (!sizes.contains(key)) {
    const double margin_s = 0.03 * budget_s + 10.0;
    const double left = budget_s - plan->Elapsed() - flights_left_s - margin_s * rounds_left;
    sizes[key] = std::max(30.0, left / rounds_left);
    plan->Save();
  }
  return sizes[key].get<double>();
}

// The training of one round into `dir`, resumable, with the job's progress and cancel.
inline TrainPredictorOptions RoundTraining(const LearnOptions& o,
                                           const config::TrainConfig& cfg,
                                           const std::string& dir,
                                           int stride,
                                           double budget_s,
                                           bool force) {
  TrainPredictorOptions t;
  t.out = dir;
  t.config = cfg;
  t.config.options.train_stride = stride;
  t.jobs = std::min(o.jobs, 3);
  t.resume = true;
  t.force = force;
  t.budget_seconds = budget_s;
  t.command = o.command;
  t.progress = o.say;
  t.cancel = o.cancel;
  return t;
}

// The flights of a dataset step: `trajectories` starts of --seed into `path`, flown by the TSG
// or (relabel_models) by that model's L-TSG and labelled by the TSG; resumable.
inline DatasetOptions StepFlights(const LearnOptions& o,
                                  int trajectories,
                                  const fs::path& path,
                                  const std::string& relabel_models) {
  DatasetOptions d;
  d.trajectories = trajectories;
  d.jobs = o.jobs;
  d.seed = o.seed;
  d.out_path = path.string();
  d.resume = true;
  d.command = o.command;
  d.relabel_models = relabel_models;
  d.round = 1;
  return d;
}

// An evaluation campaign: `runs` runs of --eval-seed into `dir`, TSG and the L-TSG of `models`.
inline CampaignOptions EvaluationCampaign(const LearnOptions& o,
                                          const std::string& models,
                                          int runs,
                                          const fs::path& dir) {
  CampaignOptions c;
  c.runs = runs;
  c.governors = {"tsg", "ltsg"};
  c.models_dir = models;
  c.jobs = o.jobs;
  c.seed = o.eval_seed;
  c.out_dir = dir.string();
  c.resume = fs::exists(dir);
  c.retain = Retain::kSummary;
  c.command = o.command;
  return c;
}

// learn.md's steps table: one row per finished step, its wall time from the plan.
struct StepsTable {
  const Plan& plan;
  const config::TrainConfig& cfg;
  std::string md = "## Steps\n\n| step | what | wall time (s) |\n|---|---|---|\n";
  bool cut = false;  // a time allowance stopped some training
  void Row(const char* step, const std::string& what) {
    const json& steps = plan.j["steps"];
    if (steps.contains(step))
      md += fmt::format("| {} | {} | {:.0f} |\n", step, what, steps[step].get<double>());
  }
  void Training(const char* step, const std::string& dir, const char* budget_key) {
    if (!plan.j["steps"].contains(step) || !fs::exists(fs::path(dir) / "model.json")) return;
    const double b = plan.j["sizes"].value(budget_key, 0.0);
    Row(step,
        fmt::format("epochs {}{}", Epochs(dir, cfg.options.max_epochs, cfg.options.patience, &cut),
                    b > 0.0 ? fmt::format("; allowance {:.0f} s", b) : std::string()));
  }
  // The total, and how to make the same model again (n: the trajectories).
  std::string Close(const LearnOptions& o, int n, const fs::path& work) const {
    std::string s = fmt::format("{}\nTotal {:.1f} min", md, plan.Elapsed() / 60.0);
    if (o.budget_minutes > 0.0) s += fmt::format(" of a {:g} min budget", o.budget_minutes);
    s += ".\n\n";
    s += cut ? fmt::format(
                   "A time allowance cut some training: its epochs depend on the "
                   "machine's speed. `--budget-minutes 0 --trajectories {} --max-epochs "
                   "E` fixes every size (docs/learning.md).",
                   n)
             : fmt::format(
                   "No training was cut by its time allowance: `--budget-minutes 0 "
                   "--trajectories {}` with the same other arguments gives this model "
                   "bit for bit on this machine.",
                   n);
    return s + fmt::format(" Work files: {}/.\n", work.string());
  }
};

// The evaluation's line in the command's last message.
inline std::string EvaluationLine(const std::string& what,
                                  long docked,
                                  long runs,
                                  long violations,
                                  double avoided,
                                  double speedup,
                                  const std::string& delta_v_ratio) {
  return fmt::format(
      "\n  evaluation ({}): L-TSG docked {}/{}, {} violations, {:.1f} % of bisections avoided, "
      "{:.2f}x faster per update than the TSG, delta-V ratio {}",
      what, docked, runs, violations, 100.0 * avoided, speedup, delta_v_ratio);
}

}  // namespace ltsg::run::learn_steps
