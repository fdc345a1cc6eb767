// SPDX-License-Identifier: MIT
// `ltsg learn FAMILY.toml`: one model for a family of orbits (docs/learning.md, "One model for a
// family of orbits"). The steps of learn_model.cpp, each over the family's orbits: one dataset
// per training orbit, both rounds trained on all of them, and the evaluation on unseen orbits.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

#include "learn_steps.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/campaign_summary.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/run/campaign.hpp"
#include "ltsg/run/learn_model.hpp"
#include "ltsg/run/output_lock.hpp"
#include "ltsg/run/train_predictor.hpp"

namespace ltsg::run {
namespace {

using namespace learn_steps;  // NOLINT(google-build-using-namespace): this command's steps

constexpr double kDeg = 180.0 / std::numbers::pi;

json FamilyArguments(const config::Family& f, const LearnOptions& o) {
  return json{{"family", f.orbits.name},
              {"family_hash", f.orbits.hash},
              {"config", ConfigIdentity(o.config)},
              {"budget_minutes", o.budget_minutes},
              {"trajectories", o.trajectories},
              {"trajectories_per_orbit", o.trajectories_per_orbit},
              {"max_epochs", o.max_epochs},
              {"eval_runs", o.eval_runs},
              {"eval_orbits", o.eval_orbits},
              {"seed", o.seed},
              {"eval_seed", o.eval_seed}};
}

// Member `index` of `seed`, named and written to <work>/orbits/<tag>.toml (its resolved text:
// `ltsg simulate` flies it as it is).
config::Scenario Orbit(const config::Family& f,
                       std::uint64_t seed,
                       int index,
                       const std::string& tag,
                       const fs::path& work) {
  const std::string name = fmt::format("{}-{}", f.orbits.name, tag);
  config::Scenario sc = config::MemberScenario(f, config::SampleOrbit(f, seed, index), name);
  const fs::path file = work / "orbits" / (tag + ".toml");
  if (!fs::exists(file)) {
    fs::create_directories(file.parent_path());
    io::WriteFileAtomic(file.string(),
                        fmt::format("# Orbit {} of seed {} of the family {} ({}), drawn by ltsg "
                                    "learn.\n",
                                    index, seed, f.orbits.name, f.source) +
                            sc.resolved_toml);
  }
  sc.source = file.string();
  return sc;
}

std::string OrbitText(const config::Scenario& sc) {
  const astro::OrbitalElements& c = sc.chief;
  return fmt::format("{:.0f} km x {:.0f} km, e {:.4f}, i {:.1f} deg",
                     c.a_km * (1.0 - c.e) - sc.body_radius_km,
                     c.a_km * (1.0 + c.e) - sc.body_radius_km, c.e, c.i_rad * kDeg);
}

// The evaluation over the unseen orbits, summed: runs, docked, violations, update counts.
struct Totals {
  long runs = 0, docked_tsg = 0, docked_ltsg = 0, violations = 0;
  long active = 0, bisections = 0, verified = 0, rejected = 0;
  double dv_tsg = 0.0, dv_ltsg = 0.0;      // sums of run means x runs
  double time_tsg = 0.0, time_ltsg = 0.0;  // sums of update time x active updates
  long active_tsg = 0;
  void Add(const record::GovernorSummary& t, const record::GovernorSummary& l) {
    runs += l.runs;
    docked_tsg += t.successes;
    docked_ltsg += l.successes;
    violations += t.violations_total + l.violations_total;
    active += l.totals.active_updates;
    bisections += l.totals.bisection_updates;
    verified += l.totals.learned_verified;
    rejected += l.totals.learned_rejected;
    dv_tsg += t.delta_v_mean_km_s * static_cast<double>(t.runs);
    dv_ltsg += l.delta_v_mean_km_s * static_cast<double>(l.runs);
    time_tsg += t.update_time_mean_s * static_cast<double>(t.totals.active_updates);
    active_tsg += t.totals.active_updates;
    time_ltsg += l.update_time_mean_s * static_cast<double>(l.totals.active_updates);
  }
  double Avoided() const {
    return active > 0 ? 1.0 - static_cast<double>(bisections) / static_cast<double>(active) : 0.0;
  }
  double Speedup() const {
    return time_ltsg > 0.0 && active_tsg > 0 ? (time_tsg / static_cast<double>(active_tsg)) /
                                                   (time_ltsg / static_cast<double>(active))
                                             : 0.0;
  }
};

std::string FamilyReport(const config::Family& f,
                         const LearnOptions& o,
                         const config::TrainConfig& cfg,
                         const Plan& plan,
                         const std::string& out,
                         const fs::path& work,
                         const std::vector<config::Scenario>& eval_orbits,
                         const std::vector<record::CampaignSummary>& evals) {
  const json& sizes = plan.j["sizes"];
  std::string md = fmt::format("# ltsg learn: {} (family {})\n\n",
                               fs::path(out).filename().string(), f.orbits.name);
  md += fmt::format(
      "Family `{}` ({}, {}), base scenario {}, budget {}, seed {}, {} job(s). Command: `{}`.\n\n",
      f.orbits.name, f.orbits.hash.substr(0, 12), f.source, f.scenario_path,
      o.budget_minutes > 0.0 ? fmt::format("{:g} min", o.budget_minutes) : std::string("none"),
      o.seed, plan.j.value("jobs", o.jobs), plan.j.value("command", std::string()));
  const auto& r = f.orbits;
  md += fmt::format(
      "Ranges: perigee altitude [{:g}, {:g}] km, e [{:g}, {:g}], i [{:g}, {:g}] deg, RAAN "
      "[{:g}, {:g}] deg, argument of perigee [{:g}, {:g}] deg, true anomaly at t = 0 [{:g}, {:g}] "
      "deg.\n\n",
      r.perigee_altitude_km.lo, r.perigee_altitude_km.hi, r.eccentricity.lo, r.eccentricity.hi,
      r.inclination_rad.lo * kDeg, r.inclination_rad.hi * kDeg, r.raan_rad.lo * kDeg,
      r.raan_rad.hi * kDeg, r.argp_rad.lo * kDeg, r.argp_rad.hi * kDeg, r.nu0_rad.lo * kDeg,
      r.nu0_rad.hi * kDeg);
  if (!evals.empty()) {
    Totals all;
    std::string rows;
    for (std::size_t k = 0; k < evals.size(); ++k) {
      const record::GovernorSummary* t = evals[k].Find("tsg");
      const record::GovernorSummary* l = evals[k].Find("ltsg");
      if (t == nullptr || l == nullptr) continue;
      all.Add(*t, *l);
      Totals one;
      one.Add(*t, *l);
      rows += fmt::format(
          "| {} | {} | {} / {} | {} / {} | {} | {:.1f} % | {} / {} | {} | {:.2f}x |\n",
          fs::path(eval_orbits[k].source).stem().string(), OrbitText(eval_orbits[k]), t->successes,
          t->runs, l->successes, l->runs, t->violations_total + l->violations_total,
          100.0 * one.Avoided(), l->totals.learned_verified, l->totals.learned_rejected,
          Ratio(l->delta_v_mean_km_s, t->delta_v_mean_km_s), one.Speedup());
    }
    md += fmt::format(
        "## What it achieved on {} orbits it was never trained on\n\nEach orbit drawn from the "
        "family by --eval-seed {} (its scenario in {}/orbits/), {} runs of seed {} each: TSG and "
        "L-TSG from the same starts, the base scenario's hybrid rule.\n\n",
        evals.size(), o.eval_seed, work.string(), evals.front().runs, o.eval_seed);
    md += "| | TSG | L-TSG |\n|---|---|---|\n";
    md += fmt::format("| docked | {} / {} | {} / {} |\n", all.docked_tsg, all.runs, all.docked_ltsg,
                      all.runs);
    md += fmt::format("| constraint violations (both) | {} | |\n", all.violations);
    md += fmt::format("| bisections avoided | 0 % | {:.1f} % |\n", 100.0 * all.Avoided());
    md += fmt::format("| proposals verified / rejected | - | {} / {} |\n", all.verified,
                      all.rejected);
    md += fmt::format("| mean delta-V (km/s) | {:.4f} | {:.4f} (ratio {}) |\n",
                      all.dv_tsg / static_cast<double>(all.runs),
                      all.dv_ltsg / static_cast<double>(all.runs), Ratio(all.dv_ltsg, all.dv_tsg));
    md += fmt::format("| update time | | {:.2f}x faster |\n\n", all.Speedup());
    md +=
        "| orbit | perigee x apogee altitude, e, i | TSG docked | L-TSG docked | violations | "
        "avoided | verified / rejected | delta-V ratio | speed-up |\n"
        "|---|---|---|---|---|---|---|---|---|\n" +
        rows + "\n";
    md +=
        "Update times are wall clock on this machine, both governors in each campaign. Delta-V "
        "and update time are pooled over the orbits (means over runs and over updates).\n\n";
    if (all.violations > 0)
      md += "**Constraint violations under the nominal plant: a bug, report it.**\n\n";
  } else {
    md += "No evaluation (--eval-runs 0).\n\n";
  }
  StepsTable t{plan, cfg};
  const int k = sizes.value("orbits", 0), per = o.trajectories_per_orbit;
  if (sizes.contains("probe_s_per_trajectory"))
    t.Row("probe", fmt::format("{} TSG trajectories of the first orbit on one core: {:.2f} s each",
                               kProbeTrajectories, sizes["probe_s_per_trajectory"].get<double>()));
  t.Row("dataset", fmt::format("{} orbits x {} TSG trajectories ({})", k, per,
                               sizes.value("trajectories_from", std::string())));
  t.Training("train-0", (work / "model-0").string(), "train_0_budget_s");
  t.Row("relabel-1",
        fmt::format("the {} x {} starts flown by round 0's L-TSG, labelled by the TSG", k, per));
  t.Training("train-1", out, "train_1_budget_s");
  t.Row("evaluate", fmt::format("{} unseen orbits, TSG and L-TSG", evals.size()));
  return md + t.Close(o, k * per, work);
}

}  // namespace

LearnSummary LearnFamily(const config::Family& f, const LearnOptions& o) {
  const double t_start = Now();
  CheckLearnOptions(o);
  if (o.trajectories_per_orbit < 5)
    throw InputError("--trajectories-per-orbit", std::to_string(o.trajectories_per_orbit),
                     "must be >= 5 (each orbit's dataset is split 60/20/20 by trajectory)");
  if (o.eval_runs > 0 && o.eval_orbits < 1)
    throw InputError("--eval-orbits", std::to_string(o.eval_orbits), "must be >= 1");
  if (o.config.features != learn::FeatureSet::kOrbit)
    throw InputError(o.config.source.empty() ? "--config" : o.config.source, "training.features",
                     fmt::format("= \"{}\": a family model needs \"orbit\" (features scaled by "
                                 "each orbit, docs/learning.md)",
                                 learn::ToString(o.config.features)));
  const std::string out = ResolveOutput(o.out, "--out", OutputShape::kDirectory);
  const fs::path work = ResolveOutput(out + ".learn", "--out", OutputShape::kDirectory);
  const OutputLock lock(work.string(), o.command.empty() ? "ltsg learn" : o.command);
  std::vector<std::string> inputs = {f.source, f.scenario_path};
  if (!o.config.source.empty()) inputs.push_back(o.config.source);
  CheckInputsOutside(out, inputs, "--out");
  CheckInputsOutside(work.string(), inputs, "--out");
  Plan plan = StartOrResume(FamilyArguments(f, o), o, work, out);
  const double budget_s = 60.0 * o.budget_minutes;
  const int jobs = o.jobs;
  const int per = o.trajectories_per_orbit;
  LearnSummary summary;
  auto interrupted = [&](const std::string& step) {
    summary.interrupted = true;
    summary.message =
        fmt::format("interrupted in step {}; rerun the same command with --resume", step);
    summary.seconds = plan.Elapsed();
    return summary;
  };
  json& sizes = plan.j["sizes"];
  const int runs_per_orbit = o.eval_runs > 0 ? std::max(1, o.eval_runs / o.eval_orbits) : 0;
  const int eval_orbit_count = o.eval_runs > 0 ? o.eval_orbits : 0;
  const auto flight_s = [&] {
    if (sizes.contains("probe_s_per_trajectory"))
      return kParallelCost * sizes["probe_s_per_trajectory"].get<double>();
    return plan.j["steps"].value("dataset", 0.0) * jobs / sizes["trajectories"].get<int>();
  };
  const auto eval_s = [&] {
    return eval_orbit_count * runs_per_orbit * kEvalCost * flight_s() / jobs;
  };
  const config::Scenario first = Orbit(f, o.seed, 0, "train-000", work);
  if (!sizes.contains("trajectories")) {
    int n = o.trajectories;
    if (n == 0) {
      const Probe p = FlyProbe(first, o.seed);
      sizes["probe_s_per_trajectory"] = p.seconds_per_trajectory;
      sizes["probe_samples_per_trajectory"] = p.samples_per_trajectory;
      const double t = flight_s();
      const double want = kFlightShare * (budget_s - eval_s()) * jobs / ((1.0 + kRelabelCost) * t);
      n = static_cast<int>(
          std::clamp(std::floor(want), double{kMinTrajectories}, double{kMaxTrajectories}));
      sizes["trajectories_from"] =
          fmt::format("from the budget: {:.2f} s per TSG trajectory", p.seconds_per_trajectory);
      plan.j["steps"]["probe"] = Now() - t_start;
    } else {
      sizes["trajectories_from"] = "--trajectories";
    }
    const int orbits = std::max(2, (n + per - 1) / per);
    sizes["orbits"] = orbits;
    sizes["trajectories"] = orbits * per;
    plan.Save();
    if (o.say)
      o.say(
          fmt::format("learn: family {}: {} training orbits x {} trajectories, {} unseen "
                      "orbits x {} evaluation runs",
                      f.orbits.name, orbits, per, eval_orbit_count, runs_per_orbit));
  }
  const int orbits = sizes["orbits"].get<int>();
  std::vector<config::Scenario> train_orbits = {first};
  train_orbits.reserve(static_cast<std::size_t>(orbits));
  for (int k = 1; k < orbits; ++k)
    train_orbits.push_back(Orbit(f, o.seed, k, fmt::format("train-{:03}", k), work));
  std::vector<config::Scenario> eval_orbits;
  eval_orbits.reserve(static_cast<std::size_t>(eval_orbit_count));
  for (int k = 0; k < eval_orbit_count; ++k)
    eval_orbits.push_back(Orbit(f, o.eval_seed, k, fmt::format("eval-{:03}", k), work));

  // The starts of every training orbit, flown by the TSG or by a model's L-TSG; progress
  // summed over the orbits.
  const auto data_path = [&](const char* kind, int k) {
    return work / "data" / fmt::format("{}-{:03}.h5", kind, k);
  };
  auto fly = [&](const char* kind, const std::string& relabel_models, const char* step) {
    fs::create_directories(work / "data");
    const double t0 = Now();
    for (int k = 0; k < orbits; ++k) {
      const DatasetOptions d = StepFlights(o, per, data_path(kind, k), relabel_models);
      const auto progress = [&, k](const Progress& p) {
        if (!o.progress) return;
        Progress all = p;
        all.done = k * per + p.done;
        all.total = orbits * per;
        all.resumed = p.resumed;
        all.elapsed_s = Now() - t0;
        o.progress(step, all);
      };
      if (GenerateDataset(train_orbits[static_cast<std::size_t>(k)], d, progress, o.cancel)
              .interrupted)
        return false;
    }
    return true;
  };
  if (!RunStep(&plan, "dataset", data_path("dataset", orbits - 1), o,
               fmt::format("{} orbits x {} TSG trajectories", orbits, per),
               [&] { return fly("dataset", "", "dataset"); }))
    return interrupted("dataset");

  config::TrainConfig cfg = o.config;
  if (o.max_epochs > 0) cfg.options.max_epochs = o.max_epochs;
  auto allowance = [&](const char* key, int rounds_left, double flights_left_s) {
    return RoundAllowance(&plan, key, budget_s, rounds_left, flights_left_s);
  };
  auto train = [&](const std::vector<const char*>& kinds, const std::string& dir, int stride,
                   double budget, bool force) {
    TrainPredictorOptions t = RoundTraining(o, cfg, dir, stride, budget, force);
    for (const char* kind : kinds)
      for (int k = 0; k < orbits; ++k) {
        t.data.push_back(data_path(kind, k).string());
        t.data_scenarios.push_back(train_orbits[static_cast<std::size_t>(k)]);
      }
    t.family = &f;
    return TrainPredictor(f.base, t).outcome != TrainPredictorSummary::Outcome::kInterrupted;
  };
  const int n = orbits * per;
  const int stride = cfg.options.train_stride;
  const fs::path model0 = work / "model-0";
  const double budget0 =
      allowance("train_0_budget_s", 2, n * kRelabelCost * flight_s() / jobs + eval_s());
  if (!RunStep(&plan, "train-0", model0 / "model.json", o,
               fmt::format("round 0 on the {} orbits' TSG datasets{}", orbits,
                           budget0 > 0.0 ? fmt::format(", {:.0f} s allowance", budget0) : ""),
               [&] { return train({"dataset"}, model0.string(), stride, budget0, false); }))
    return interrupted("train-0");
  if (!RunStep(&plan, "relabel-1", data_path("relabel-1", orbits - 1), o,
               fmt::format("the {} x {} starts flown by round 0's L-TSG, labelled by the TSG",
                           orbits, per),
               [&] { return fly("relabel-1", model0.string(), "relabel"); }))
    return interrupted("relabel-1");
  const double budget1 = allowance("train_1_budget_s", 1, eval_s());
  if (!RunStep(&plan, "train-1", fs::path(out) / "model.json", o,
               fmt::format("round 1 on the TSG and relabelled datasets into {}{}", out,
                           budget1 > 0.0 ? fmt::format(", {:.0f} s allowance", budget1) : ""),
               [&] {
                 return train({"dataset", "relabel-1"}, out, 2 * stride, budget1, o.force);
               }))
    return interrupted("train-1");

  const auto campaign_dir = [&](int k) { return work / "evaluate" / fmt::format("eval-{:03}", k); };
  if (eval_orbit_count > 0) {
    if (!RunStep(&plan, "evaluate", campaign_dir(eval_orbit_count - 1) / "summary.json", o,
                 fmt::format("{} unseen orbits x {} runs of seed {}, TSG and L-TSG",
                             eval_orbit_count, runs_per_orbit, o.eval_seed),
                 [&] {
                   const double t0 = Now();
                   for (int k = 0; k < eval_orbit_count; ++k) {
                     const fs::path dir = campaign_dir(k);
                     if (fs::exists(dir / "summary.json")) continue;
                     const CampaignOptions c = EvaluationCampaign(o, out, runs_per_orbit, dir);
                     const auto progress = [&, k](const Progress& p) {
                       if (!o.progress) return;
                       Progress all = p;
                       all.done = k * p.total + p.done;  // p.total: runs x governors
                       all.total = eval_orbit_count * p.total;
                       all.elapsed_s = Now() - t0;
                       o.progress("evaluate", all);
                     };
                     fs::create_directories(dir.parent_path());
                     if (!RunCampaign(eval_orbits[static_cast<std::size_t>(k)], c, progress,
                                      o.cancel)
                              .complete)
                       return false;
                   }
                   return true;
                 }))
      return interrupted("evaluate");
    for (int k = 0; k < eval_orbit_count; ++k)
      summary.orbit_evaluations.push_back(
          io::ReadCampaignSummary((campaign_dir(k) / "summary.json").string()));
  }
  summary.report = FamilyReport(f, o, cfg, plan, out, work, eval_orbits, summary.orbit_evaluations);
  io::WriteFileAtomic((work / "learn.md").string(), summary.report);
  io::WriteFileAtomic((fs::path(out) / "learn.md").string(), summary.report);
  summary.seconds = plan.Elapsed();
  summary.message = fmt::format("{}: family model trained in {:.1f} min; report {}/learn.md", out,
                                summary.seconds / 60.0, out);
  if (!summary.orbit_evaluations.empty()) {
    Totals all;
    for (const record::CampaignSummary& e : summary.orbit_evaluations)
      if (e.Find("tsg") != nullptr && e.Find("ltsg") != nullptr)
        all.Add(*e.Find("tsg"), *e.Find("ltsg"));
    summary.message += EvaluationLine(
        fmt::format("{} unseen orbits, {} runs", summary.orbit_evaluations.size(), all.runs),
        all.docked_ltsg, all.runs, all.violations, all.Avoided(), all.Speedup(),
        Ratio(all.dv_ltsg, all.dv_tsg));
  }
  return summary;
}

}  // namespace ltsg::run
