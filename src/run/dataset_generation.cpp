// SPDX-License-Identifier: MIT
#include "ltsg/run/dataset_generation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>

#include "ltsg/common/errors.hpp"
#include "ltsg/digest/sha256.hpp"
#include "ltsg/governor/expert_shadow.hpp"
#include "ltsg/governor/shift_governor.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/run/output_lock.hpp"
#include "ltsg/run/output_path.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/run/worker_pool.hpp"
#include "ltsg/sim/dispersion.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::run {

namespace fs = std::filesystem;
using config::Scenario;

namespace {

// Flies `gov` from dispersed start `index` of `seed`, recording the trajectory; `*s` gets the
// trajectory's identity and start.
sim::MissionResult FlyFromStart(const Scenario& sc,
                                const governor::ClosedLoopModel& model,
                                governor::ShiftGovernor* gov,
                                std::uint64_t seed,
                                std::uint64_t index,
                                io::TrajectorySamples* s) {
  const sim::DispersedStart d = DispersedStartOf(sc, model, seed, index);
  sim::MissionOptions mo = sc.mission;
  mo.record_trajectory = true;
  sim::MissionResult m = sim::RunMission(model, gov, d.deputy_eci, mo);
  s->index = index;
  s->success = m.success;
  s->initial_deputy_eci = d.deputy_eci;
  return m;
}

// Appends the recorded row of an update with its label.
void AddSample(const sim::TrajectorySample& row, double label_s, io::TrajectorySamples* s) {
  s->time_s.push_back(row.t_s);
  s->chief_eci.push_back(row.chief);
  s->deputy_eci.push_back(row.deputy);
  s->t_back_s.push_back(label_s);
}

}  // namespace

io::TrajectorySamples SampleTrajectory(const Scenario& sc,
                                       const governor::ClosedLoopModel& model,
                                       const governor::TerminalCertificate* cert,
                                       std::uint64_t seed,
                                       std::uint64_t index) {
  governor::TsgGovernor tsg(model, sc.tsg, cert);
  io::TrajectorySamples s;
  const sim::MissionResult m = FlyFromStart(sc, model, &tsg, seed, index, &s);
  // Samples: t = 0 (the initial shift) and every active update, each at its own step.
  std::vector<std::size_t> steps = {0};
  for (const auto& u : m.updates) steps.push_back(static_cast<std::size_t>(u.step));
  for (const std::size_t k : steps) {
    if (k >= m.trajectory.size()) break;
    AddSample(m.trajectory[k], m.trajectory[k].t_back_s, &s);
  }
  return s;
}

io::TrajectorySamples RelabelTrajectory(const Scenario& sc,
                                        const governor::ClosedLoopModel& model,
                                        const governor::TerminalCertificate* cert,
                                        const learn::PredictorModel& predictor,
                                        std::uint64_t seed,
                                        std::uint64_t index) {
  GovernorInstance flown = MakeGovernor("ltsg", sc, model, cert, &predictor);
  governor::ExpertShadow shadow(*flown.get(), model, sc.tsg, cert);
  io::TrajectorySamples s;
  const sim::MissionResult m = FlyFromStart(sc, model, &shadow, seed, index, &s);
  for (const governor::ExpertShadow::Label& l : shadow.labels()) {
    const std::size_t k = static_cast<std::size_t>(l.step);
    if (k >= m.trajectory.size()) break;
    if (!std::isfinite(l.expert_t_back_s))  // the start is drawn feasible for the TSG
      throw InputError(sc.source, "dispersion",
                       fmt::format("trajectory {} of seed {}: no feasible initial shift for the "
                                   "TSG (nothing to label the start with)",
                                   index, seed));
    AddSample(m.trajectory[k], l.expert_t_back_s, &s);
    s.t_back_prev_s.push_back(l.t_back_prev_s);
  }
  return s;
}

io::RelabelProvenance RelabelProvenanceOf(const Scenario& sc,
                                          const std::string& models_dir,
                                          int round) {
  if (round < 1) throw InputError("--round", std::to_string(round), "must be >= 1");
  const std::string dir = models_dir.empty() ? run::DefaultModelDir(sc) : models_dir;
  const governor::HybridOptions h = HybridOptionsOf(sc);
  io::RelabelProvenance p;
  fs::path name = fs::path(dir).lexically_normal();
  if (name.filename().empty()) name = name.parent_path();  // "models/leo/"
  p.model_name = name.filename().string();
  p.model_sha256 = digest::Sha256Hex(io::ReadTextFile((fs::path(dir) / "model.json").string()));
  p.rule = fmt::format("n1={} n2={} eps_s={:g} extrapolate={}", h.n1, h.n2, h.eps_s,
                       h.extrapolate ? 1 : 0);
  if (h.lanes > 1) p.rule += fmt::format(" lanes={}", h.lanes);
  p.round = round;
  return p;
}

io::DatasetResult GenerateDataset(const Scenario& sc,
                                  const DatasetOptions& o,
                                  const std::function<void(const Progress&)>& progress,
                                  const std::atomic<bool>* cancel) {
  if (o.trajectories < 1)
    throw InputError("--trajectories", std::to_string(o.trajectories), "must be >= 1");
  const std::string out_path = run::ResolveOutput(o.out_path, "--out", run::OutputShape::kFile);
  if (sc.has_faults())
    throw InputError(sc.source, "faults",
                     "datasets are generated with the nominal plant: remove [faults] (labels "
                     "must not depend on a fault realization)");
  if (sc.tsg.max_prediction_steps > 0)
    throw InputError(sc.source, "governor.max_prediction_steps",
                     "datasets are labelled by the unbounded bisection: set it to 0 (a budget "
                     "is a flight rule, it would change the labels)");
  const bool relabel = !o.relabel_models.empty();
  std::optional<learn::PredictorModel> predictor;
  std::optional<io::RelabelProvenance> provenance;
  if (relabel) {
    predictor = io::ReadModel(o.relabel_models, &sc);  // checked against the scenario
    provenance = RelabelProvenanceOf(sc, o.relabel_models, o.round);
  }
  // One job per output and shard (shards of one dataset share the parts directory).
  const run::OutputLock lock(out_path, o.command.empty() ? "ltsg dataset" : o.command,
                             fmt::format("shard-{}-of-{}", o.shard_index, o.shard_count));
  if (fs::exists(out_path)) {
    if (!o.resume) throw InputError(out_path, "--out", "exists; remove it or choose another --out");
    // A finished file: resuming the same dataset does nothing, another one is refused.
    const io::Dataset have = io::ReadDataset(out_path);
    const auto differs = [&](const char* key, const std::string& was, const std::string& now) {
      throw InputError(out_path, key,
                       fmt::format("the finished dataset was made with {} = {}, this command asks "
                                   "for {}; choose another --out (nothing was changed)",
                                   key, was, now));
    };
    if (have.scenario_hash != sc.hash)
      differs("scenario_hash", have.scenario_hash.substr(0, 12), sc.hash.substr(0, 12));
    if (have.seed != o.seed) differs("--seed", std::to_string(have.seed), std::to_string(o.seed));
    if (have.trajectory_index.size() != static_cast<std::size_t>(o.trajectories))
      differs("--trajectories", std::to_string(have.trajectory_index.size()),
              std::to_string(o.trajectories));
    auto who = [](const std::optional<io::RelabelProvenance>& p) {
      return p ? fmt::format("{} ({}, {}, round {})", p->model_name, p->model_sha256.substr(0, 12),
                             p->rule, p->round)
               : std::string("none (TSG trajectories)");
    };
    if (have.relabel != provenance) differs("--relabel-with", who(have.relabel), who(provenance));
    io::DatasetResult res;
    res.path = out_path;
    res.assembled = true;
    res.already_complete = true;
    res.parts_done = res.parts_total = res.parts_present = o.trajectories;
    return res;
  }
  io::OpenDatasetParts(sc, out_path, o.seed, o.trajectories, o.resume, o.shard_count, provenance);

  std::vector<std::uint64_t> todo;
  int total = 0, resumed = 0;
  for (int k = o.shard_index; k < o.trajectories; k += o.shard_count) {
    ++total;
    if (fs::exists(io::DatasetPartPath(out_path, static_cast<std::uint64_t>(k)))) {
      ++resumed;
    } else {
      todo.push_back(static_cast<std::uint64_t>(k));
    }
  }
  const ScenarioModel flight(sc);  // the nominal model: datasets refuse [faults] above
  const std::size_t finished = RunTasks(
      todo.size(), o.jobs, cancel, resumed, total,
      [&](std::size_t i) {
        const io::TrajectorySamples s =
            relabel ? RelabelTrajectory(sc, flight.model(), flight.certificate(), *predictor,
                                        o.seed, todo[i])
                    : SampleTrajectory(sc, flight.model(), flight.certificate(), o.seed, todo[i]);
        io::WriteDatasetPart(out_path, s);
      },
      progress);
  const int done = resumed + static_cast<int>(finished);
  io::DatasetResult res;
  res.path = out_path;
  res.parts_done = done;
  res.parts_total = total;
  res.interrupted = done < total;
  if (res.interrupted || !o.assemble) return res;
  io::DatasetResult a = io::AssembleDataset(out_path, o.keep_parts);
  a.parts_done = done;
  a.parts_total = total;
  return a;
}

}  // namespace ltsg::run
