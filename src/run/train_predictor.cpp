// SPDX-License-Identifier: MIT
#include "ltsg/run/train_predictor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ltsg/common/errors.hpp"
#include "ltsg/digest/sha256.hpp"
#include "ltsg/governor/hybrid_governor.hpp"
#include "ltsg/governor/prediction.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/io/dataset.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/grid_record.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/learn/trainer.hpp"
#include "ltsg/run/output_lock.hpp"
#include "ltsg/run/output_path.hpp"
#include "ltsg/run/training_data.hpp"
#include "ltsg/run/worker_pool.hpp"

namespace ltsg::run {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using Outcome = TrainPredictorSummary::Outcome;

bool Cancelled(const std::atomic<bool>* cancel) { return cancel != nullptr && cancel->load(); }

// Fraction of (evenly spaced) test windows whose predicted shift, clipped like the hybrid
// governor clips it, passes one closed-loop verification.
void VerifyShare(const config::Scenario& sc,
                 const governor::ClosedLoopModel& model,
                 const governor::TerminalCertificate* cert,
                 const learn::TrajectoryTable& table,
                 const learn::PhaseLayout& layout,
                 int phase,
                 const std::vector<int>& test,
                 int max_windows,
                 learn::PhaseModel* pm) {
  const std::vector<std::int64_t> ends = learn::PhaseWindows(table, layout, phase, test);
  if (ends.empty() || max_windows <= 0) return;
  learn::EigenNet net(pm->weights);
  const std::size_t n = std::min<std::size_t>(ends.size(), static_cast<std::size_t>(max_windows));
  long ok = 0;
  const int w = pm->spec.window;
  for (std::size_t r = 0; r < n; ++r) {
    const std::int64_t j = ends[r * ends.size() / n];
    const std::size_t s = static_cast<std::size_t>(j);
    const double y = net.Forward(table.x.data() + (j - w + 1) * table.feature_count, w);
    const double prev = table.t_back_prev_s[s];
    const double cand = governor::ClipProposal(pm->Shift(y, prev), prev, sc.tsg.tolerance_s);
    const long k = std::lround(table.time_s[s] / sc.closed_loop.dt_s);
    if (governor::PredictClosedLoop(model, k, table.deputy_eci[s], cand, cert).feasible) ++ok;
  }
  pm->metrics.verified_windows = static_cast<long>(n);
  pm->metrics.test_verified_share = static_cast<double>(ok) / static_cast<double>(n);
}

// `timing` says how long the training took (resumed runs included, see TrainResult).
std::string Report(const learn::PredictorModel& m,
                   const config::TrainConfig& c,
                   const std::string& timing) {
  std::string s = fmt::format(
      "# Training report: {}\n\nScenario `{}` ({}), dataset SHA-256 `{}`, features `{}`, "
      "network `{}` trained in {} precision, seed {}, LibTorch {}, {}. Config: {}.\n\n",
      m.name, m.scenario_name, m.scenario_hash.substr(0, 12), m.dataset_sha256.substr(0, 16),
      learn::ToString(m.features), learn::ToString(c.options.architecture),
      learn::ToString(c.options.precision), m.seed, m.libtorch_version, timing,
      c.source.empty() ? "built-in defaults" : c.source);
  s += "| phase | window | h / dropout / batch / lr / eta | epochs (best) | windows train/val/test "
       "| "
       "val loss | test loss | test MSE (s^2) | test MAE (s) | unsafe | verified |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : m.phases) {
    const auto& x = p.metrics;
    s += fmt::format(
        "| {} | {} | {} / {} / {} / {:g} / {:g} | {} ({}) | {} / {} / {} | {:.3e} | "
        "{:.3e} | {:.3e} | {:.3f} | {:.1f} % | {} |\n",
        learn::ToString(p.spec.kind), p.spec.window, p.hyper.hidden, p.hyper.dropout, p.hyper.batch,
        p.hyper.learning_rate, p.hyper.eta, x.epochs_run, x.best_epoch, x.train_windows,
        x.validation_windows, x.test_windows, x.validation_loss, x.test_loss, x.test_mse_s2,
        x.test_mae_s, 100.0 * x.test_unsafe_share,
        x.verified_windows > 0
            ? fmt::format("{:.1f} % of {}", 100.0 * x.test_verified_share, x.verified_windows)
            : std::string("-"));
  }
  s += "\n`unsafe`: test predictions closer to 0 than the label. `verified`: test windows whose "
       "predicted shift, clipped to [t_back_prev, 0], passes one closed-loop verification (-: "
       "not measured; a family model is measured by its evaluation on unseen orbits).\n";
  return s;
}

// What decides a training's weights, as "key=value" items: the dataset, the options, the
// scenario and each phase's hyperparameters. The grid key (the first items) is what every grid
// record of one search shares; the text is recorded in model.json, and a finished model of
// another text is another training.
struct TrainingSetup {
  std::vector<std::pair<std::string, std::string>> items;
  std::size_t grid_items = 0;  ///< items[0, grid_items) make the grid key

  void Add(std::string key, std::string value) {
    items.emplace_back(std::move(key), std::move(value));
  }
  std::string Join(std::size_t n) const {
    std::string s;
    for (std::size_t i = 0; i < n; ++i)
      s += fmt::format("{}{}={}", i == 0 ? "" : " ", items[i].first, items[i].second);
    return s;
  }
  std::string GridKey() const { return Join(grid_items); }
  std::string Text() const { return Join(items.size()); }

  // The setup of a recorded text (model.json): items split at the first '='.
  static TrainingSetup FromText(const std::string& text) {
    TrainingSetup t;
    std::istringstream in(text);
    for (std::string item; in >> item;) {
      const std::size_t eq = item.find('=');
      t.Add(eq == std::string::npos ? item : item.substr(0, eq),
            eq == std::string::npos ? "" : item.substr(eq + 1));
    }
    return t;
  }
  // "max_epochs: 1 there, 2 here; ..." for the items that differ from `theirs`.
  std::string Diff(const TrainingSetup& theirs) const {
    const std::map<std::string, std::string> a(theirs.items.begin(), theirs.items.end());
    const std::map<std::string, std::string> b(items.begin(), items.end());
    std::string out;
    auto add = [&](const std::string& k, const std::string& x, const std::string& y) {
      out += fmt::format("{}{}: {} there, {} here", out.empty() ? "" : "; ", k, x, y);
    };
    for (const auto& [k, v] : a) {
      const auto it = b.find(k);
      if (it == b.end())
        add(k, v, "none");
      else if (it->second != v)
        add(k, v, it->second);
    }
    for (const auto& [k, v] : b)
      if (a.find(k) == a.end()) add(k, "none", v);
    return out.empty() ? "the same setup, written differently" : out;
  }
};

// The datasets trained on, as one table with its splits.
struct TrainingData {
  std::vector<io::Dataset> datasets;
  std::string files;   ///< "a.h5, b.h5" for messages
  std::string hashes;  ///< content hashes joined by '+'
  std::string sha256;  ///< of one dataset its content hash, of a union the hash of `hashes`
  learn::TrajectoryTable table;
  std::vector<int> train, val, test;
};

// Reads and checks the datasets against the scenario, and refuses degenerate windows and folds
// before any work, naming the key.
TrainingData LoadTrainingData(const config::Scenario& sc, const TrainPredictorOptions& o) {
  const config::TrainConfig& cfg = o.config;
  TrainingData d;
  for (const std::string& path : o.data) {
    d.datasets.push_back(io::ReadDataset(path));
    for (std::size_t i = 0; i + 1 < d.datasets.size(); ++i)
      if (d.datasets[i].content_sha256 == d.datasets.back().content_sha256)
        throw InputError(path, "--data",
                         fmt::format("is the same dataset as {} (content_sha256 {}): each "
                                     "dataset is given once, or its windows would count twice",
                                     o.data[i], d.datasets.back().content_sha256.substr(0, 12)));
    if (o.family == nullptr) {
      CheckDatasetMatchesScenario(d.datasets.back(), sc);
    } else {
      const config::Scenario& member = o.data_scenarios.at(d.datasets.size() - 1);
      CheckDatasetMatchesScenario(d.datasets.back(), member);
      if (const std::string why = config::WhyOutside(o.family->orbits, member); !why.empty())
        throw InputError(path, "--data",
                         fmt::format("flown with {}, outside the family {}: {}", member.source,
                                     o.family->source, why),
                         ExitCode::kDataset);
    }
    d.files += (d.files.empty() ? "" : ", ") + path;
    d.hashes += (d.hashes.empty() ? "" : "+") + d.datasets.back().content_sha256;
  }
  d.sha256 =
      d.datasets.size() == 1 ? d.datasets.front().content_sha256 : digest::Sha256Hex(d.hashes);
  if (o.family != nullptr && o.data_scenarios.size() != o.data.size())
    throw InputError("--data", "", "a family training needs the member scenario of each dataset");
  if ((o.family != nullptr) != (cfg.features == learn::FeatureSet::kOrbit))
    throw InputError(cfg.source.empty() ? "--config" : cfg.source, "training.features",
                     o.family != nullptr
                         ? "a family model needs features = \"orbit\" (scaled by each orbit)"
                         : "\"orbit\" features make a family model: train it on a family "
                           "(ltsg learn FAMILY.toml)");
  d.table = TrainingTable(d.datasets, cfg.features,
                          constraints::SideSign(sc.closed_loop.constraints.approach),
                          sc.closed_loop.mu_km3_s2);
  d.train = learn::TrajectoriesOfSplit(d.table, 0);
  d.val = learn::TrajectoriesOfSplit(d.table, 1);
  d.test = learn::TrajectoriesOfSplit(d.table, 2);
  if (d.train.empty() || d.val.empty())
    throw InputError(d.files, "/trajectories/split", "needs training and validation trajectories",
                     ExitCode::kDataset);
  for (std::size_t p = 0; p < sc.phases.phases.size(); ++p) {
    const learn::PhaseSpec& spec = sc.phases.phases[p];
    const int phase = static_cast<int>(p);
    const std::size_t n_train = learn::PhaseWindows(d.table, sc.phases, phase, d.train).size();
    const std::size_t n_val = learn::PhaseWindows(d.table, sc.phases, phase, d.val).size();
    if (n_train < 2 || n_val < 1)
      throw InputError(sc.source, fmt::format("learning.window_{}", learn::ToString(spec.kind)),
                       fmt::format("= {}: the training data give {} training and {} validation "
                                   "windows of that length in phase {} (at least 2 and 1 are "
                                   "needed): a shorter window, or more or longer trajectories",
                                   spec.window, n_train, n_val, learn::ToString(spec.kind)));
  }
  if (!o.grid.empty() && static_cast<std::size_t>(cfg.folds) > d.train.size() + d.val.size())
    throw InputError("--folds", std::to_string(cfg.folds),
                     fmt::format("more folds than the {} training and validation trajectories of "
                                 "the cross-validation",
                                 d.train.size() + d.val.size()));
  return d;
}

TrainingSetup MakeTrainingSetup(const config::Scenario& sc,
                                const TrainPredictorOptions& o,
                                const learn::TrainOptions& opt,
                                const TrainingData& data,
                                const std::vector<learn::HyperParams>& hyper) {
  const config::TrainConfig& cfg = o.config;
  TrainingSetup t;
  t.Add("dataset", data.hashes);
  t.Add("features", learn::ToString(cfg.features));
  t.Add("label", learn::ToString(opt.label));
  t.Add("architecture", learn::ToString(opt.architecture));
  t.Add("max_epochs", fmt::format("{}", opt.max_epochs));
  t.Add("patience", fmt::format("{}", opt.patience));
  t.Add("seed", fmt::format("{}", opt.seed));
  t.Add("train_stride", fmt::format("{}", opt.train_stride));
  t.Add("validation_stride", fmt::format("{}", opt.validation_stride));
  t.Add("folds", fmt::format("{}", cfg.folds));
  if (opt.precision != learn::Precision::kDouble)
    t.Add("precision", learn::ToString(opt.precision));
  t.grid_items = t.items.size();
  t.Add("scenario", o.family != nullptr ? o.family->orbits.hash : sc.hash);
  t.Add("verify_windows", fmt::format("{}", cfg.verify_windows));
  t.Add("near_km", fmt::format("{}", sc.phases.near_distance_km));
  for (std::size_t p = 0; p < hyper.size(); ++p) {
    const learn::HyperParams& h = hyper[p];
    t.Add(fmt::format("{}:w", learn::ToString(sc.phases.phases[p].kind)),
          fmt::format("{},h={},dropout={},batch={},lr={},eta={}", sc.phases.phases[p].window,
                      h.hidden, h.dropout, h.batch, h.learning_rate, h.eta));
  }
  if (!o.grid.empty()) t.Add("grid_sha256", digest::Sha256Hex(io::ReadTextFile(o.grid)));
  if (o.budget_seconds > 0.0) t.Add("budget_s", fmt::format("{:.1f}", o.budget_seconds));
  return t;
}

// A finished model in --out: kept when it is this training's (--resume: true, nothing to do),
// replaced only when asked (--force), else refused (README, "Outputs").
bool FinishedModelIsOurs(const std::string& out_dir,
                         const TrainPredictorOptions& o,
                         const TrainingSetup& setup) {
  if (!fs::exists(fs::path(out_dir) / "model.json")) return false;
  std::string theirs;  // stays "" for an unreadable model: not this training's
  try {
    theirs = io::ReadModel(out_dir).training_setup;
  } catch (const std::runtime_error&) {
  }
  const std::string ours = setup.Text();
  if (o.resume && theirs == ours) return true;
  if (!o.force && theirs == ours)
    throw InputError(out_dir, "--out",
                     "holds the finished model of this same training: pass --resume to keep "
                     "it (nothing to do), or --force to train it again");
  if (!o.force) {
    const std::string why = theirs.empty()
                                ? std::string("a model trained before ltsg recorded its setup")
                                : fmt::format("a model of another training ({})",
                                              setup.Diff(TrainingSetup::FromText(theirs)));
    throw InputError(
        out_dir, "--out",
        fmt::format("holds {}. Pass --force to replace it, or choose another --out", why));
  }
  return false;
}

// What a training step tells TrainPredictor: done (with this outcome) or go on.
using Step = std::optional<std::pair<Outcome, std::string>>;

// Grid search with k-fold cross-validation: this shard's configurations (records kept on
// --resume), then, on the process that trains, the best configuration of each phase into
// `chosen`. Every record must be of this search.
Step RunGridSearch(const config::Scenario& sc,
                   const TrainPredictorOptions& o,
                   const learn::TrainOptions& opt,
                   const TrainingData& data,
                   const TrainingSetup& setup,
                   const fs::path& work,
                   const std::function<void(const std::string&)>& say,
                   std::vector<learn::HyperParams>* chosen) {
  const config::TrainConfig& cfg = o.config;
  const learn::PhaseLayout& layout = sc.phases;
  const config::HyperGrid grid = io::LoadHyperGrid(o.grid);
  const std::size_t g = grid.size(), phases = layout.phases.size(), total = g * phases;
  std::vector<int> cv_trajs = data.train;
  cv_trajs.insert(cv_trajs.end(), data.val.begin(), data.val.end());
  std::sort(cv_trajs.begin(), cv_trajs.end());
  fs::create_directories(work / "grid");
  auto record = [&](std::size_t t) {
    return work / "grid" /
           fmt::format("{}-{:05d}.json", learn::ToString(layout.phases[t / g].kind), t % g);
  };
  auto checked = [&](std::size_t t) {
    return io::ReadGridRecord(record(t).string(), setup.GridKey(), layout.phases[t / g].window,
                              grid.At(t % g), t % g, o.grid, (work / "grid").string());
  };
  std::vector<std::size_t> mine;
  for (std::size_t t = 0; t < total; ++t) {
    if (static_cast<int>(t % static_cast<std::size_t>(o.shard_count)) != o.shard_index) continue;
    if (o.resume && fs::exists(record(t))) {
      checked(t);
      continue;
    }
    mine.push_back(t);
  }
  std::atomic<int> done{0};
  say(fmt::format("grid search: {} configurations x {} phases, {}-fold CV; shard {}/{}: {} to run",
                  g, phases, cfg.folds, o.shard_index, o.shard_count, mine.size()));
  RunTasks(mine.size(), o.jobs, o.cancel, 0, static_cast<int>(mine.size()),
           [&](std::size_t i) {
             const std::size_t t = mine[i];
             const int phase = static_cast<int>(t / g);
             const learn::PhaseSpec& spec = layout.phases[static_cast<std::size_t>(phase)];
             const learn::HyperParams h = grid.At(t % g);
             const learn::CrossValidationResult cv =
                 learn::CrossValidate(data.table, layout, phase, h, cv_trajs, cfg.folds, opt);
             if (cv.interrupted) return;
             io::GridRecord r{learn::ToString(spec.kind),
                              spec.window,
                              setup.GridKey(),
                              t % g,
                              h,
                              cfg.folds,
                              cv.mean_validation_loss,
                              cv.fold_validation_loss,
                              cv.fold_best_epoch};
             io::WriteFileAtomic(record(t).string(), io::GridRecordJson(r));
             say(fmt::format("  [{}/{}] {} config {}: mean validation loss {:.4e}", ++done,
                             mine.size(), r.phase, t % g, cv.mean_validation_loss));
           },
           {});
  if (!o.all_true(!Cancelled(o.cancel)))
    return std::pair{Outcome::kInterrupted,
                     std::string("interrupted during the grid search; rerun with --resume")};
  if (!o.train_final) return std::pair{Outcome::kLeftToOthers, std::string()};
  std::size_t present = 0;
  for (std::size_t t = 0; t < total; ++t) present += fs::exists(record(t)) ? 1 : 0;
  if (present < total)
    return std::pair{Outcome::kGridShardDone,
                     fmt::format("shard {}/{} done; {} of {} grid records present: rerun with "
                                 "--resume (no --shard) once every shard is done to train the "
                                 "final models",
                                 o.shard_index, o.shard_count, present, total)};
  for (std::size_t p = 0; p < phases; ++p) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < g; ++c) {
      const double v = checked(p * g + c).mean_validation_loss;
      if (v < best) {
        best = v;
        (*chosen)[p] = grid.At(c);
      }
    }
    const learn::HyperParams& h = (*chosen)[p];
    say(
        fmt::format("grid search: {} selects h {} dropout {} batch {} lr {:g} eta {:g} (mean "
                    "validation loss {:.4e})",
                    learn::ToString(layout.phases[p].kind), h.hidden, h.dropout, h.batch,
                    h.learning_rate, h.eta, best));
  }
  return std::nullopt;
}

// Per phase, the seconds of epochs it may spend (0: no limit) out of o.budget_seconds of wall
// time. A phase's cost is its training windows x window x 4h(h + F), the multiply-adds of an
// LSTM step; phases share o.jobs workers, so phase p gets budget * min(1, jobs * cost_p / sum).
std::vector<double> PhaseAllowances(const config::Scenario& sc,
                                    const TrainPredictorOptions& o,
                                    const TrainingData& data,
                                    const std::vector<learn::HyperParams>& chosen) {
  const std::size_t phases = sc.phases.phases.size();
  std::vector<double> out(phases, 0.0);
  if (o.budget_seconds <= 0.0) return out;
  std::vector<double> cost(phases, 0.0);
  double total = 0.0;
  const double f = data.table.feature_count;
  for (std::size_t p = 0; p < phases; ++p) {
    const double windows = static_cast<double>(
        learn::PhaseWindows(data.table, sc.phases, static_cast<int>(p), data.train).size());
    const double h = chosen[p].hidden;
    cost[p] = windows * sc.phases.phases[p].window * 4.0 * h * (h + f);
    total += cost[p];
  }
  for (std::size_t p = 0; p < phases; ++p)
    out[p] = o.budget_seconds * (total > 0.0 ? std::min(1.0, o.jobs * cost[p] / total)
                                             : 1.0 / static_cast<double>(phases));
  return out;
}

// The final training of every phase (checkpointed in `work`), its test metrics and the
// closed-loop verified share of its test windows.
std::vector<learn::TrainResult> TrainFinalModels(
    const config::Scenario& sc,
    const TrainPredictorOptions& o,
    const learn::TrainOptions& opt,
    const TrainingData& data,
    const std::vector<learn::HyperParams>& chosen,
    const fs::path& work,
    const std::function<void(const std::string&)>& say) {
  const learn::PhaseLayout& layout = sc.phases;
  const std::size_t phases = layout.phases.size();
  const governor::ClosedLoopModel model(sc.chief, sc.closed_loop);
  std::unique_ptr<governor::TerminalCertificate> cert;
  if (sc.tsg.verification == governor::Verification::kCertified)
    cert = std::make_unique<governor::TerminalCertificate>(model, sc.certificate);
  std::vector<learn::TrainResult> results(phases);
  const std::vector<double> allowance = PhaseAllowances(sc, o, data, chosen);
  RunTasks(phases, o.jobs, o.cancel, 0, static_cast<int>(phases),
           [&](std::size_t p) {
             const std::string name = learn::ToString(layout.phases[p].kind);
             const int phase = static_cast<int>(p);
             learn::TrainOptions po = opt;
             po.seed = opt.seed + 1000 * static_cast<std::uint64_t>(p);
             po.checkpoint_path = (work / (name + ".ckpt")).string();
             po.resume = o.resume;
             po.max_epoch_seconds = allowance[p];
             results[p] = learn::TrainPhase(
                 data.table, layout, phase, chosen[p], data.train, data.val, po,
                 [&](const learn::EpochReport& r) {
                   say(fmt::format(
                       "  {:<7} epoch {:>3}/{} train {:.4e} val {:.4e} best {:.4e} @ {} ({:.1f} s)",
                       name, r.epoch, r.max_epochs, r.train_loss, r.validation_loss,
                       r.best_validation_loss, r.best_epoch, r.seconds));
                 });
             if (results[p].interrupted) return;
             learn::PhaseModel& pm = results[p].model;
             pm.metrics =
                 learn::EvaluatePhase(data.table, layout, phase, pm, data.test, opt.penalty);
             // A family's test windows fly many orbits: the evaluation on unseen orbits
             // measures their proposals instead (docs/learning.md).
             if (o.family == nullptr)
               VerifyShare(sc, model, cert.get(), data.table, layout, phase, data.test,
                           o.config.verify_windows, &pm);
             say(fmt::format(
                 "  {:<7} done: best epoch {} of {}{}, test MAE {:.3f} s, unsafe {:.1f} %, "
                 "verified {}",
                 name, pm.metrics.best_epoch, pm.metrics.epochs_run,
                 results[p].out_of_time ? fmt::format(" (time allowance {:.0f} s)", allowance[p])
                                        : std::string(),
                 pm.metrics.test_mae_s, 100.0 * pm.metrics.test_unsafe_share,
                 pm.metrics.verified_windows > 0
                     ? fmt::format("{:.1f} %", 100.0 * pm.metrics.test_verified_share)
                     : std::string("not measured")));
           },
           {});
  return results;
}

// model.json, the phase weights, training.md and history.json, validated once written; then
// the checkpoints go.
void WriteTrainedModel(const config::Scenario& sc,
                       const TrainPredictorOptions& o,
                       const learn::TrainOptions& opt,
                       const TrainingData& data,
                       const TrainingSetup& setup,
                       const std::vector<learn::TrainResult>& results,
                       const std::string& out_dir,
                       const fs::path& work,
                       double seconds) {
  const learn::PhaseLayout& layout = sc.phases;
  learn::PredictorModel m;
  m.name = fs::path(out_dir).filename().string();
  m.scenario_name = sc.name;
  m.scenario_hash = sc.hash;
  m.dataset_sha256 = data.sha256;
  m.seed = opt.seed;
  m.libtorch_version = learn::LibTorchVersion();
  m.training_setup = setup.Text();
  m.features = o.config.features;
  m.period_s = data.datasets.front().period_s;
  if (o.family != nullptr) {
    m.scenario_name = o.family->orbits.name;
    m.scenario_hash = o.family->orbits.hash;
    m.period_s = 0.0;
    m.family = o.family->orbits;
  }
  m.near_distance_km = layout.near_distance_km;
  json history = json::object();
  double epoch_seconds = 0.0;
  bool resumed = false;
  for (std::size_t p = 0; p < results.size(); ++p) {
    m.phases.push_back(results[p].model);
    history[learn::ToString(layout.phases[p].kind)] = {
        {"train_loss", results[p].train_history},
        {"validation_loss", results[p].validation_history}};
    epoch_seconds += results[p].epoch_seconds;
    resumed = resumed || results[p].resumed;
  }
  const std::string timing =
      fmt::format("wall time {:.0f} s{}, epochs {:.0f} s summed over phases{}", seconds,
                  resumed ? " in the last run" : "", epoch_seconds,
                  resumed ? " and over every run since the first" : "");
  io::WriteModel(
      m, out_dir,
      {{"training.md", Report(m, o.config, timing)}, {"history.json", history.dump(1) + "\n"}});
  io::ReadModel(out_dir, o.family != nullptr ? nullptr : &sc);  // validate what was written
  for (const learn::PhaseSpec& spec : layout.phases)
    fs::remove(work / (std::string(learn::ToString(spec.kind)) + ".ckpt"));
  if (fs::is_empty(work)) fs::remove(work);
}

}  // namespace

TrainPredictorSummary TrainPredictor(const config::Scenario& sc, const TrainPredictorOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  };
  TrainPredictorSummary summary;
  summary.phases = static_cast<int>(sc.phases.phases.size());
  auto Done = [&](Outcome outcome, std::string message) {
    summary.outcome = outcome;
    summary.message = std::move(message);
    summary.seconds = elapsed();
    return summary;
  };
  if (o.jobs < 1) throw InputError("--jobs", "", "must be >= 1");
  if (o.data.empty()) throw InputError("--data", "", "at least one dataset is required");
  const std::string out_dir = run::ResolveOutput(o.out, "--out", run::OutputShape::kDirectory);
  const TrainingData data = LoadTrainingData(sc, o);
  learn::TrainOptions opt = o.config.options;
  opt.label = o.config.label;
  opt.penalty = sc.closed_loop.constraints.approach == constraints::ApproachSide::kPlusVbar
                    ? learn::PenaltySide::kUnder
                    : learn::PenaltySide::kOver;
  opt.cancel = o.cancel;
  opt.data_sha256 = data.sha256;
  const fs::path work = out_dir + ".work";
  // The model directory and its .work belong to this job; grid shards of one search share
  // them (one lock each), like campaign shards.
  const run::OutputLock out_lock(out_dir, o.command.empty() ? "ltsg train" : o.command,
                                 o.lock_role);
  // The model directory is replaced whole when written: never over the command's own inputs,
  // and over something that is not a model only when asked (README, "Outputs").
  std::vector<std::string> inputs = o.data;
  inputs.push_back(sc.source);
  if (!o.grid.empty()) inputs.push_back(o.grid);
  run::CheckInputsOutside(out_dir, inputs, "--out");
  if (!o.force && !run::AbsentOrEmpty(out_dir) && !fs::exists(fs::path(out_dir) / "model.json"))
    throw InputError(out_dir, "--out",
                     "holds files and no model.json (not an ltsg model): training would replace "
                     "them; pass --force to replace them, or choose another --out");
  fs::create_directories(work);
  std::mutex print_mutex;
  const std::function<void(const std::string&)> say = [&](const std::string& line) {
    if (!o.progress) return;
    const std::lock_guard<std::mutex> lock(print_mutex);
    o.progress(line);
  };
  if (!o.train_final && o.grid.empty()) return Done(Outcome::kLeftToOthers, "");
  std::vector<learn::HyperParams> chosen;
  for (const learn::PhaseSpec& spec : sc.phases.phases)
    chosen.push_back(o.config.hyper[static_cast<std::size_t>(spec.kind)]);
  const TrainingSetup setup = MakeTrainingSetup(sc, o, opt, data, chosen);
  if (FinishedModelIsOurs(out_dir, o, setup))
    return Done(Outcome::kAlreadyTrained,
                fmt::format("{}: already trained by this training; nothing to do", out_dir));
  if (!o.grid.empty())
    if (const Step s = RunGridSearch(sc, o, opt, data, setup, work, say, &chosen))
      return Done(s->first, s->second);
  const std::vector<learn::TrainResult> results =
      TrainFinalModels(sc, o, opt, data, chosen, work, say);
  for (const auto& r : results)
    if (r.interrupted || Cancelled(o.cancel))
      return Done(
          Outcome::kInterrupted,
          fmt::format("interrupted; checkpoints in {}/; rerun with --resume", work.string()));
  summary.seconds = elapsed();
  WriteTrainedModel(sc, o, opt, data, setup, results, out_dir, work, summary.seconds);
  return Done(Outcome::kTrained, fmt::format("{}: {} phase models, {:.0f} s", out_dir,
                                             summary.phases, summary.seconds));
}

}  // namespace ltsg::run
