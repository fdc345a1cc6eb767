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
#include "ltsg/io/dataset.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/io/output_lock.hpp"
#include "ltsg/io/output_path.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/learn/trainer.hpp"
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
void VerifyShare(const io::Scenario& sc,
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
                   const io::TrainConfig& c,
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
        "{:.3e} | {:.3e} | {:.3f} | {:.1f} % | {:.1f} % of {} |\n",
        learn::ToString(p.spec.kind), p.spec.window, p.hyper.hidden, p.hyper.dropout, p.hyper.batch,
        p.hyper.learning_rate, p.hyper.eta, x.epochs_run, x.best_epoch, x.train_windows,
        x.validation_windows, x.test_windows, x.validation_loss, x.test_loss, x.test_mse_s2,
        x.test_mae_s, 100.0 * x.test_unsafe_share, 100.0 * x.test_verified_share,
        x.verified_windows);
  }
  s += "\n`unsafe`: test predictions closer to 0 than the label. `verified`: test windows whose "
       "predicted shift, clipped to [t_back_prev, 0], passes one closed-loop verification.\n";
  return s;
}

// The "key=value" items of two training setups that differ: "max_epochs: 1 there, 2 here".
std::string SetupDifference(const std::string& theirs, const std::string& ours) {
  auto items = [](const std::string& s) {
    std::map<std::string, std::string> m;
    std::istringstream in(s);
    for (std::string item; in >> item;) {
      const std::size_t eq = item.find('=');
      const std::string key = eq == std::string::npos ? item : item.substr(0, eq);
      m[key] = eq == std::string::npos ? "" : item.substr(eq + 1);
    }
    return m;
  };
  const auto a = items(theirs), b = items(ours);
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

std::string ReadText(const fs::path& p) { return io::ReadTextFile(p.string()); }

}  // namespace

TrainPredictorSummary TrainPredictor(const io::Scenario& sc, const TrainPredictorOptions& options) {
  const TrainPredictorOptions& o = options;
  const auto t_start = std::chrono::steady_clock::now();
  TrainPredictorSummary summary;
  auto Done = [&](Outcome outcome, std::string message) {
    summary.outcome = outcome;
    summary.message = std::move(message);
    summary.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return summary;
  };
  const io::TrainConfig& cfg = o.config;
  if (o.jobs < 1) throw InputError("--jobs", "", "must be >= 1");
  if (o.data.empty()) throw InputError("--data", "", "at least one dataset is required");
  const std::string out_dir = io::ResolveOutput(o.out, "--out", io::OutputShape::kDirectory);
  std::vector<io::Dataset> datasets;
  std::string data_files, data_hashes;
  for (const std::string& path : o.data) {
    datasets.push_back(io::ReadDataset(path));
    for (std::size_t i = 0; i + 1 < datasets.size(); ++i)
      if (datasets[i].content_sha256 == datasets.back().content_sha256)
        throw InputError(path, "--data",
                         fmt::format("is the same dataset as {} (content_sha256 {}): each "
                                     "dataset is given once, or its windows would count twice",
                                     o.data[i], datasets.back().content_sha256.substr(0, 12)));
    io::CheckDatasetMatchesScenario(datasets.back(), sc);
    data_files += (data_files.empty() ? "" : ", ") + path;
    data_hashes += (data_hashes.empty() ? "" : "+") + datasets.back().content_sha256;
  }
  // One dataset is named by its content hash, a union by the hash of its members' (in order).
  const std::string data_sha256 =
      datasets.size() == 1 ? datasets.front().content_sha256 : digest::Sha256Hex(data_hashes);
  const io::Dataset& d = datasets.front();
  const learn::TrajectoryTable table = TrainingTable(
      datasets, cfg.features, constraints::SideSign(sc.closed_loop.constraints.approach));
  const learn::PhaseLayout& layout = sc.phases;
  const std::vector<int> train = learn::TrajectoriesOfSplit(table, 0);
  const std::vector<int> val = learn::TrajectoriesOfSplit(table, 1);
  const std::vector<int> test = learn::TrajectoriesOfSplit(table, 2);
  if (train.empty() || val.empty())
    throw InputError(data_files, "/trajectories/split",
                     "needs training and validation trajectories", ExitCode::kDataset);
  // Degenerate windows and folds are refused before any work, naming the key.
  for (std::size_t p = 0; p < sc.phases.phases.size(); ++p) {
    const learn::PhaseSpec& spec = sc.phases.phases[p];
    const std::size_t n_train =
        learn::PhaseWindows(table, sc.phases, static_cast<int>(p), train).size();
    const std::size_t n_val =
        learn::PhaseWindows(table, sc.phases, static_cast<int>(p), val).size();
    if (n_train < 2 || n_val < 1)
      throw InputError(sc.source, fmt::format("learning.window_{}", learn::ToString(spec.kind)),
                       fmt::format("= {}: the training data give {} training and {} validation "
                                   "windows of that length in phase {} (at least 2 and 1 are "
                                   "needed): a shorter window, or more or longer trajectories",
                                   spec.window, n_train, n_val, learn::ToString(spec.kind)));
  }
  if (!o.grid.empty() && static_cast<std::size_t>(cfg.folds) > train.size() + val.size())
    throw InputError("--folds", std::to_string(cfg.folds),
                     fmt::format("more folds than the {} training and validation trajectories of "
                                 "the cross-validation",
                                 train.size() + val.size()));
  learn::TrainOptions opt = cfg.options;
  opt.label = cfg.label;
  opt.penalty = sc.closed_loop.constraints.approach == constraints::ApproachSide::kPlusVbar
                    ? learn::PenaltySide::kUnder
                    : learn::PenaltySide::kOver;
  opt.cancel = o.cancel;
  opt.data_sha256 = data_sha256;
  const fs::path out(out_dir);
  const fs::path work = out.string() + ".work";
  // The model directory and its .work belong to this job; grid shards of one search share
  // them (one lock each), like campaign shards.
  const io::OutputLock out_lock(out_dir, o.command.empty() ? "ltsg train" : o.command, o.lock_role);
  // The model directory is replaced whole when written: never over the command's own inputs,
  // and over something that is not a model only when asked (README, "Outputs").
  std::vector<std::string> inputs = o.data;
  inputs.push_back(sc.source);
  if (!o.grid.empty()) inputs.push_back(o.grid);
  io::CheckInputsOutside(out_dir, inputs, "--out");
  if (!o.force && !io::AbsentOrEmpty(out_dir) && !fs::exists(out / "model.json"))
    throw InputError(out_dir, "--out",
                     "holds files and no model.json (not an ltsg model): training would replace "
                     "them; pass --force to replace them, or choose another --out");
  fs::create_directories(work);
  std::mutex print_mutex;
  auto say = [&](const std::string& line) {
    if (!o.progress) return;
    const std::lock_guard<std::mutex> lock(print_mutex);
    o.progress(line);
  };
  const std::size_t phases = layout.phases.size();
  summary.phases = static_cast<int>(phases);
  if (!o.train_final && o.grid.empty()) return Done(Outcome::kLeftToOthers, "");
  std::vector<learn::HyperParams> chosen(phases);
  for (std::size_t p = 0; p < phases; ++p)
    chosen[p] = cfg.hyper[static_cast<std::size_t>(layout.phases[p].kind)];

  // What every grid record of this training shares: a record of another setup is never mixed
  // in. The finished model records it with the rest of what decides its weights.
  const std::string setup = fmt::format(
      "dataset={} features={} label={} architecture={} max_epochs={} patience={} seed={} "
      "train_stride={} validation_stride={} folds={}{}",
      data_hashes, learn::ToString(cfg.features), learn::ToString(opt.label),
      learn::ToString(opt.architecture), opt.max_epochs, opt.patience, opt.seed, opt.train_stride,
      opt.validation_stride, cfg.folds,
      opt.precision == learn::Precision::kDouble
          ? std::string()
          : std::string(" precision=") + learn::ToString(opt.precision));
  std::string training_setup = fmt::format("{} scenario={} verify_windows={} near_km={}", setup,
                                           sc.hash, cfg.verify_windows, layout.near_distance_km);
  for (std::size_t p = 0; p < phases; ++p) {
    const learn::HyperParams& h = chosen[p];
    training_setup += fmt::format(" {}:w={},h={},dropout={},batch={},lr={},eta={}",
                                  learn::ToString(layout.phases[p].kind), layout.phases[p].window,
                                  h.hidden, h.dropout, h.batch, h.learning_rate, h.eta);
  }
  if (!o.grid.empty()) training_setup += " grid_sha256=" + digest::Sha256Hex(ReadText(o.grid));
  // A finished model in --out: kept when it is this training's (--resume), replaced only when
  // asked (--force), else refused (README, "Outputs").
  if (fs::exists(out / "model.json")) {
    std::string theirs;  // stays "" for an unreadable model: not this training's
    try {
      theirs = io::ReadModel(out_dir).training_setup;
    } catch (const std::runtime_error&) {
    }
    if (o.resume && theirs == training_setup)
      return Done(Outcome::kAlreadyTrained,
                  fmt::format("{}: already trained by this training; nothing to do", out_dir));
    if (!o.force && theirs == training_setup)
      throw InputError(out_dir, "--out",
                       "holds the finished model of this same training: pass --resume to keep "
                       "it (nothing to do), or --force to train it again");
    if (!o.force) {
      const std::string why = theirs.empty()
                                  ? std::string("a model trained before ltsg recorded its setup")
                                  : fmt::format("a model of another training ({})",
                                                SetupDifference(theirs, training_setup));
      throw InputError(out_dir, "--out",
                       fmt::format("holds {}. Pass --force to replace it, or choose another "
                                   "--out",
                                   why));
    }
  }

  // ---- grid search with k-fold cross-validation ----
  if (!o.grid.empty()) {
    const io::HyperGrid grid = io::LoadHyperGrid(o.grid);
    const std::size_t g = grid.size(), total = g * phases;
    std::vector<int> cv_trajs = train;
    cv_trajs.insert(cv_trajs.end(), val.begin(), val.end());
    std::sort(cv_trajs.begin(), cv_trajs.end());
    fs::create_directories(work / "grid");
    auto record = [&](std::size_t t) {
      return work / "grid" /
             fmt::format("{}-{:05d}.json", learn::ToString(layout.phases[t / g].kind), t % g);
    };
    auto hyper_json = [](const learn::HyperParams& h) {
      return json{{"hidden", h.hidden},
                  {"dropout", h.dropout},
                  {"batch", h.batch},
                  {"learning_rate", h.learning_rate},
                  {"eta", h.eta}};
    };
    auto checked = [&](std::size_t t) {  // the record of task t, refused if of another search
      const fs::path path = record(t);
      json j;
      try {
        j = json::parse(ReadText(path));
      } catch (const json::exception& e) {
        throw InputError(path.string(), "", std::string("not valid JSON: ") + e.what());
      }
      const std::size_t phase_windows = static_cast<std::size_t>(layout.phases[t / g].window);
      if (!j.contains("setup") || j["setup"] != setup || !j.contains("window") ||
          j["window"] != phase_windows)
        throw InputError(path.string(), "setup",
                         fmt::format("grid record of another search ({}), this one is {} "
                                     "window={}: use another --out or delete {}",
                                     j.contains("setup") ? j["setup"].dump() : "no setup recorded",
                                     setup, phase_windows, (work / "grid").string()));
      if (!j.contains("hyperparameters") || j["hyperparameters"] != hyper_json(grid.At(t % g)))
        throw InputError(
            path.string(), "hyperparameters",
            fmt::format("differ from configuration {} of {}: the grid changed", t % g, o.grid));
      return j;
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
    say(
        fmt::format("grid search: {} configurations x {} phases, {}-fold CV; shard {}/{}: {} to "
                    "run",
                    g, phases, cfg.folds, o.shard_index, o.shard_count, mine.size()));
    RunTasks(mine.size(), o.jobs, o.cancel, 0, static_cast<int>(mine.size()),
             [&](std::size_t i) {
               const std::size_t t = mine[i];
               const int phase = static_cast<int>(t / g);
               const learn::HyperParams h = grid.At(t % g);
               const learn::CrossValidationResult cv =
                   learn::CrossValidate(table, layout, phase, h, cv_trajs, cfg.folds, opt);
               if (cv.interrupted) return;
               json j{
                   {"phase", learn::ToString(layout.phases[static_cast<std::size_t>(phase)].kind)},
                   {"window", layout.phases[static_cast<std::size_t>(phase)].window},
                   {"setup", setup},
                   {"config", t % g},
                   {"hyperparameters", hyper_json(h)},
                   {"folds", cfg.folds},
                   {"mean_validation_loss", cv.mean_validation_loss},
                   {"fold_validation_loss", cv.fold_validation_loss},
                   {"fold_best_epoch", cv.fold_best_epoch}};
               io::WriteFileAtomic(record(t).string(), j.dump(2) + "\n");
               say(fmt::format("  [{}/{}] {} config {}: mean validation loss {:.4e}", ++done,
                               mine.size(), j["phase"].get<std::string>(), t % g,
                               cv.mean_validation_loss));
             },
             {});
    if (!o.all_true(!Cancelled(o.cancel)))
      return Done(Outcome::kInterrupted, "interrupted during the grid search; rerun with --resume");
    if (!o.train_final) return Done(Outcome::kLeftToOthers, "");
    std::size_t present = 0;
    for (std::size_t t = 0; t < total; ++t) present += fs::exists(record(t)) ? 1 : 0;
    if (present < total)
      return Done(Outcome::kGridShardDone,
                  fmt::format("shard {}/{} done; {} of {} grid records present: rerun with "
                              "--resume (no --shard) once every shard is done to train the final "
                              "models",
                              o.shard_index, o.shard_count, present, total));
    for (std::size_t p = 0; p < phases; ++p) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t c = 0; c < g; ++c) {
        const json j = checked(p * g + c);
        const double v = j.at("mean_validation_loss").get<double>();
        if (v < best) {
          best = v;
          chosen[p] = grid.At(c);
        }
      }
      say(
          fmt::format("grid search: {} selects h {} dropout {} batch {} lr {:g} eta {:g} (mean "
                      "validation loss {:.4e})",
                      learn::ToString(layout.phases[p].kind), chosen[p].hidden, chosen[p].dropout,
                      chosen[p].batch, chosen[p].learning_rate, chosen[p].eta, best));
    }
  }

  // ---- final training of every phase ----
  const governor::ClosedLoopModel model(sc.chief, sc.closed_loop);
  std::unique_ptr<governor::TerminalCertificate> cert;
  if (sc.tsg.verification == governor::Verification::kCertified)
    cert = std::make_unique<governor::TerminalCertificate>(model, sc.certificate);
  std::vector<learn::TrainResult> results(phases);
  RunTasks(phases, o.jobs, o.cancel, 0, static_cast<int>(phases),
           [&](std::size_t p) {
             const std::string name = learn::ToString(layout.phases[p].kind);
             learn::TrainOptions po = opt;
             po.seed = opt.seed + 1000 * static_cast<std::uint64_t>(p);
             po.checkpoint_path = (work / (name + ".ckpt")).string();
             po.resume = o.resume;
             results[p] = learn::TrainPhase(
                 table, layout, static_cast<int>(p), chosen[p], train, val, po,
                 [&](const learn::EpochReport& r) {
                   say(fmt::format(
                       "  {:<7} epoch {:>3}/{} train {:.4e} val {:.4e} best {:.4e} @ {} ({:.1f} s)",
                       name, r.epoch, r.max_epochs, r.train_loss, r.validation_loss,
                       r.best_validation_loss, r.best_epoch, r.seconds));
                 });
             if (results[p].interrupted) return;
             learn::PhaseModel& pm = results[p].model;
             pm.metrics =
                 learn::EvaluatePhase(table, layout, static_cast<int>(p), pm, test, opt.penalty);
             VerifyShare(sc, model, cert.get(), table, layout, static_cast<int>(p), test,
                         cfg.verify_windows, &pm);
             say(fmt::format(
                 "  {:<7} done: best epoch {} of {}, test MAE {:.3f} s, unsafe {:.1f} %, "
                 "verified {:.1f} %",
                 name, pm.metrics.best_epoch, pm.metrics.epochs_run, pm.metrics.test_mae_s,
                 100.0 * pm.metrics.test_unsafe_share, 100.0 * pm.metrics.test_verified_share));
           },
           {});
  for (const auto& r : results)
    if (r.interrupted || Cancelled(o.cancel))
      return Done(
          Outcome::kInterrupted,
          fmt::format("interrupted; checkpoints in {}/; rerun with --resume", work.string()));
  learn::PredictorModel m;
  m.name = out.filename().string();
  m.scenario_name = sc.name;
  m.scenario_hash = sc.hash;
  m.dataset_sha256 = data_sha256;
  m.seed = opt.seed;
  m.libtorch_version = learn::LibTorchVersion();
  m.training_setup = training_setup;
  m.features = cfg.features;
  m.period_s = d.period_s;
  m.near_distance_km = layout.near_distance_km;
  json history = json::object();
  for (std::size_t p = 0; p < phases; ++p) {
    m.phases.push_back(results[p].model);
    history[learn::ToString(layout.phases[p].kind)] = {
        {"train_loss", results[p].train_history},
        {"validation_loss", results[p].validation_history}};
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  summary.seconds = seconds;
  double epoch_seconds = 0.0;
  bool resumed = false;
  for (const auto& r : results) {
    epoch_seconds += r.epoch_seconds;
    resumed = resumed || r.resumed;
  }
  const std::string timing =
      fmt::format("wall time {:.0f} s{}, epochs {:.0f} s summed over phases{}", seconds,
                  resumed ? " in the last run" : "", epoch_seconds,
                  resumed ? " and over every run since the first" : "");
  io::WriteModel(
      m, out_dir,
      {{"training.md", Report(m, cfg, timing)}, {"history.json", history.dump(1) + "\n"}});
  io::ReadModel(out_dir, &sc);  // validate what was written
  for (std::size_t p = 0; p < phases; ++p)
    fs::remove(work / (std::string(learn::ToString(layout.phases[p].kind)) + ".ckpt"));
  if (fs::is_empty(work)) fs::remove(work);
  return Done(Outcome::kTrained,
              fmt::format("{}: {} phase models, {:.0f} s", out_dir, phases, summary.seconds));
}

}  // namespace ltsg::run
