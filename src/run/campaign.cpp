// SPDX-License-Identifier: MIT
#include "ltsg/run/campaign.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "ltsg/common/errors.hpp"
#include "ltsg/digest/sha256.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/io/oem.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/io/results_file.hpp"
#include "ltsg/run/campaign_summary.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/run/output_lock.hpp"
#include "ltsg/run/output_path.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/run/worker_pool.hpp"
#include "ltsg/sim/dispersion.hpp"
#include "run/json_file.hpp"

namespace ltsg::run {

const char* RetainName(Retain r) {
  return r == Retain::kNone ? "none" : r == Retain::kFull ? "full" : "summary";
}

std::optional<Retain> ParseRetain(const std::string& name) {
  if (name == "none") return Retain::kNone;
  if (name == "summary") return Retain::kSummary;
  if (name == "full") return Retain::kFull;
  return std::nullopt;
}

const char* FormatName(TrajectoryFormat f) { return f == TrajectoryFormat::kCsv ? "csv" : "h5"; }

std::optional<TrajectoryFormat> ParseFormat(const std::string& name) {
  if (name == "h5") return TrajectoryFormat::kH5;
  if (name == "csv") return TrajectoryFormat::kCsv;
  return std::nullopt;
}

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using config::Scenario;
using digest::Sha256Hex;
using internal::ReadJsonFile;
using io::DeterministicJson;
using io::ReadAllRecords;
using io::ReadRunRecord;
using io::ReadTextFile;
using io::RecordPath;
using io::RemoveStaleTemporaries;
using io::TrajectoryPath;
using io::WriteFileAtomic;
using record::RunRecord;

json Manifest(const Scenario& sc,
              const CampaignOptions& o,
              Retain retain,
              TrajectoryFormat format) {
  json m = json::parse(io::ProgramIdentityJson());
  m["kind"] = "campaign";
  m["scenario"] = sc.name;
  m["scenario_hash"] = sc.hash;
  if (sc.has_faults()) m["faults_hash"] = sc.faults_hash;
  // Not in the scenario hash (same verdicts either way) but it sets every run's cost.
  m["verification"] =
      fmt::format("{} check_every_steps={} max_shift_s={}", governor::ToString(sc.tsg.verification),
                  sc.certificate.check_every_steps, sc.certificate.max_shift_s);
  // Not in the scenario hash either (a flight rule), but it decides runs: recorded and checked.
  m["max_prediction_steps"] = sc.tsg.max_prediction_steps;
  m["seed"] = o.seed;
  m["runs"] = o.runs;
  m["governors"] = o.governors;
  m["shard"] = fmt::format("{}/{}", o.shard_index, o.shard_count);
  m["retain"] = RetainName(retain);
  m["format"] = FormatName(format);
  if (std::find(o.governors.begin(), o.governors.end(), "ltsg") != o.governors.end()) {
    const fs::path models =
        fs::absolute(o.models_dir.empty() ? run::DefaultModelDir(sc) : o.models_dir);
    m["models"] = models.lexically_normal().string();
    std::error_code ec;
    m["models_sha256"] =
        fs::exists(models / "model.json", ec) ? Sha256Hex(ReadTextFile(models / "model.json")) : "";
    // The hybrid rule is not in the scenario hash (it does not touch datasets or models), but it
    // decides the L-TSG's runs: resume and merge must not mix two rules.
    std::string rule = fmt::format("n1={} n2={} eps_s={} extrapolate={} near_distance_km={}",
                                   sc.hybrid.n1, sc.hybrid.n2, sc.hybrid.eps_s,
                                   sc.hybrid.extrapolate, sc.phases.near_distance_km);
    if (sc.hybrid.lanes > 1) rule += fmt::format(" lanes={}", sc.hybrid.lanes);
    m["hybrid_rule"] = rule;
    // The precision decides the last bits of a prediction, so resume and merge check it; the
    // instruction set (fused multiply-adds) is recorded, not checked: shards may run on
    // different CPUs, at the price of bit identity across them (docs/performance.md).
    m["inference_precision"] = learn::ToString(sc.inference.precision);
    m["inference_isa"] = learn::ToString(sc.inference.isa);
  }
  // [mpc] is not in the scenario hash (no dataset or model uses it), but it decides the MPC's
  // runs: resume and merge check it.
  if (std::find(o.governors.begin(), o.governors.end(), "mpc") != o.governors.end())
    m["mpc_hash"] = sc.mpc_hash;
  m["command"] = o.command;
  return m;
}

// Checks that an existing directory belongs to the same campaign.
void CheckCompatible(const fs::path& dir, const json& want) {
  const json have = ReadJsonFile(dir / "manifest.json");
  for (const char* key :
       {"scenario_hash", "faults_hash", "verification", "max_prediction_steps", "seed", "runs",
        "governors", "shard", "models_sha256", "hybrid_rule", "inference_precision", "mpc_hash"}) {
    if (!have.contains(key) && !want.contains(key)) continue;
    if (!have.contains(key) || !want.contains(key) || have[key] != want[key]) {
      throw InputError((dir / "manifest.json").string(), key,
                       fmt::format("the directory holds another campaign ({} = {}, this one {}); "
                                   "use a new --out",
                                   key, have.contains(key) ? have[key].dump() : "missing",
                                   want.contains(key) ? want[key].dump() : "missing"));
    }
  }
}

// A trajectory read from `source` for results.h5, checked against its record: a damaged or
// foreign one is never copied.
record::TrajectoryTable Checked(record::TrajectoryTable t,
                                const RunRecord& r,
                                const std::string& source) {
  return io::CheckedTrajectory(std::move(t), r, source);
}

record::TrajectoryTable StagedTrajectory(const fs::path& dir, const RunRecord& r) {
  const fs::path p = io::StagedTrajectoryPath(dir, r.governor, r.run_index);
  return Checked(io::ReadStagedTrajectory(p), r, p.string());
}

}  // namespace

RunRecord FlyCase(const Scenario& sc,
                  const governor::ClosedLoopModel& model,
                  const governor::TerminalCertificate* certificate,
                  const std::string& gov_name,
                  std::uint64_t seed,
                  std::uint64_t run_index,
                  record::TrajectoryTable* trajectory,
                  const learn::PredictorModel* predictor_model,
                  const std::atomic<bool>* cancel) {
  const sim::DispersedStart d = DispersedStartOf(sc, model, seed, run_index, cancel);
  const GovernorInstance gov = MakeGovernor(gov_name, sc, model, certificate, predictor_model);
  const sim::MissionResult m = gov.Fly(model, d.deputy_eci, MissionOptionsOf(sc, seed, run_index));
  RunRecord r = record::RecordOfMission(sc.hash, {gov_name, seed, run_index, d.draws}, m);
  r.rejected = d.rejected;
  r.relative_eci = d.relative_eci;
  if (trajectory != nullptr) *trajectory = record::TableOf(m.trajectory);
  return r;
}

namespace {

// How a campaign directory keeps its runs: --retain and --format, from the options or, when
// resuming, from its manifest.
struct KeptFiles {
  fs::path dir;
  Retain retain = Retain::kSummary;
  TrajectoryFormat format = TrajectoryFormat::kH5;
  bool full_h5() const { return retain == Retain::kFull && format == TrajectoryFormat::kH5; }
  bool full_csv() const { return retain == Retain::kFull && format == TrajectoryFormat::kCsv; }
  fs::path Trajectory(const std::string& g, std::uint64_t k) const {
    return full_h5() ? io::StagedTrajectoryPath(dir, g, k) : TrajectoryPath(dir, g, k);
  }
};

// Checks the directory against the options: a new or empty one, or (with --resume) a campaign
// of the same manifest, whose kept files it adopts. True when that campaign is complete.
bool OpenCampaignDirectory(const Scenario& sc, const CampaignOptions& o, KeptFiles* kept) {
  const fs::path& dir = kept->dir;
  kept->retain = o.retain.value_or(Retain::kSummary);
  kept->format = o.format.value_or(TrajectoryFormat::kH5);
  if (!fs::exists(dir / "manifest.json")) {
    if (fs::exists(dir) && !fs::is_empty(dir))
      throw InputError(dir.string(), "--out",
                       "holds other files and no campaign manifest; choose an empty or new --out");
    return false;
  }
  if (!o.resume)
    throw InputError(dir.string(), "--out",
                     "already holds a campaign; pass --resume to continue it, or a new --out");
  const json have = ReadJsonFile(dir / "manifest.json");
  const std::string retain = have.value("retain", std::string("summary"));
  if (o.retain && retain != RetainName(*o.retain))
    throw InputError((dir / "manifest.json").string(), "--retain",
                     fmt::format("the campaign keeps \"{}\" and its runs so far were kept that "
                                 "way; resume without --retain (or with --retain {})",
                                 retain, retain));
  kept->retain = ParseRetain(retain).value_or(Retain::kSummary);
  // Campaigns of an ltsg without results.h5 kept CSV trajectories.
  const std::string format = have.value("format", std::string("csv"));
  if (o.format && format != FormatName(*o.format))
    throw InputError((dir / "manifest.json").string(), "--format",
                     fmt::format("the campaign keeps its trajectories as \"{}\"; resume "
                                 "without --format (or with --format {})",
                                 format, format));
  kept->format = ParseFormat(format).value_or(TrajectoryFormat::kCsv);
  CheckCompatible(dir, Manifest(sc, o, kept->retain, kept->format));
  RemoveStaleTemporaries(dir);
  if (!fs::exists(dir / "summary.json")) return false;  // written last: complete when present
  std::string missing;
  for (const char* f : {"results.h5", "runs.csv", "failures.csv"})
    if (missing.empty() && !fs::exists(dir / f)) missing = f;
  if (missing.empty()) return true;
  // An aggregate was deleted: rebuilt from the records when they were kept, else refused
  // (never reported as written).
  if (kept->retain == Retain::kNone || kept->full_h5())
    throw InputError((dir / missing).string(), "--resume",
                     fmt::format("is missing from this finished campaign and cannot be "
                                 "rebuilt: its {} lived only there (--retain {}); fly the "
                                 "campaign again into a new --out",
                                 kept->retain == Retain::kNone ? "records" : "trajectories",
                                 RetainName(kept->retain)));
  fs::remove(dir / "summary.json");
  return false;
}

struct Task {
  std::uint64_t run;
  std::string gov;
};

// The (run, governor) pairs of this shard still to fly; `resumed` counts those whose records
// are kept. Every kept record must be one of this campaign's, its kept trajectory bit for bit.
std::vector<Task> RunsToFly(
    const Scenario& sc, const CampaignOptions& o, const KeptFiles& kept, int* total, int* resumed) {
  std::vector<Task> todo;
  for (int k = o.shard_index; k < o.runs; k += o.shard_count) {
    for (const auto& g : o.governors) {
      ++*total;
      const fs::path rec = RecordPath(kept.dir, g, static_cast<std::uint64_t>(k));
      if (!fs::exists(rec)) {
        todo.push_back({static_cast<std::uint64_t>(k), g});
        continue;
      }
      const RunRecord r = ReadRunRecord(rec.string(), /*require_checksum=*/true);
      const char* bad = r.seed != o.seed                               ? "seed"
                        : r.scenario_hash != sc.hash                   ? "scenario_hash"
                        : r.governor != g                              ? "governor"
                        : r.run_index != static_cast<std::uint64_t>(k) ? "run_index"
                                                                       : nullptr;
      if (bad != nullptr)
        throw InputError(rec.string(), bad,
                         fmt::format("the record belongs to another campaign (seed {}, scenario "
                                     "{}, governor {}, run {}; this one: seed {}, scenario {}); "
                                     "the directory was mixed: use a new --out",
                                     r.seed, r.scenario_hash.substr(0, 12), r.governor, r.run_index,
                                     o.seed, sc.hash.substr(0, 12)));
      if (kept.retain == Retain::kFull && !fs::exists(kept.Trajectory(g, r.run_index)))
        throw InputError(rec.string(), "--retain",
                         "the campaign keeps full trajectories but this run's is missing");
      if (kept.full_h5()) StagedTrajectory(kept.dir, r);
      if (kept.full_csv()) {
        const fs::path p = TrajectoryPath(kept.dir, g, r.run_index);
        Checked(io::ReadTrajectoryCsv(p.string()), r, p.string());
      }
      ++*resumed;
    }
  }
  return todo;
}

// results.h5, runs.csv, failures.csv and summary.json of this shard's records; then what
// results.h5 now holds (staged trajectories) or what --retain none does not keep is removed.
void WriteAggregates(const Scenario& sc, const CampaignOptions& o, const KeptFiles& kept) {
  const fs::path& dir = kept.dir;
  std::vector<RunRecord> records = ReadAllRecords(dir, o.governors);
  // Keep only this shard's records (a shared directory may hold other ranks' runs).
  const auto shard_count = static_cast<std::uint64_t>(o.shard_count);
  std::erase_if(records, [&](const RunRecord& r) {
    return static_cast<int>(r.run_index % shard_count) != o.shard_index ||
           r.run_index >= static_cast<std::uint64_t>(o.runs);
  });
  SortRecords(&records, o.governors);
  io::WriteCampaignAggregates(
      dir, sc, SummarizeCampaign(sc, o.seed, o.runs, o.governors, records), records,
      kept.full_h5()    ? "full"
      : kept.full_csv() ? "csv"
                        : RetainName(kept.retain),
      kept.full_h5() ? io::TrajectorySource([&](const RunRecord& r) {
        return std::optional<record::TrajectoryTable>(StagedTrajectory(dir, r));
      })
                     : io::TrajectorySource());
  // results.h5 holds the trajectories now (summary.json, written last, says it is complete).
  if (kept.full_h5())
    for (const RunRecord& r : records)
      fs::remove(io::StagedTrajectoryPath(dir, r.governor, r.run_index));
  if (kept.retain == Retain::kNone) {
    for (const auto& g : o.governors) fs::remove_all(dir / "runs" / g);
    std::error_code ec;
    fs::remove(dir / "runs", ec);  // only if no other governor's records remain
  }
}

}  // namespace

CampaignResult RunCampaign(const Scenario& sc,
                           const CampaignOptions& o,
                           const std::function<void(const CampaignProgress&)>& progress,
                           const std::atomic<bool>* cancel) {
  if (o.runs < 1) throw InputError("--runs", std::to_string(o.runs), "must be >= 1");
  if (o.governors.empty()) throw InputError("--governor", "", "at least one governor");
  for (const auto& g : o.governors) CheckGovernorName(g);
  const std::optional<learn::PredictorModel> predictor_model =
      PredictorModelFor(o.governors, sc, o.models_dir);
  CampaignResult result;
  result.out_dir = run::ResolveOutput(o.out_dir, "--out", run::OutputShape::kDirectory);
  KeptFiles kept;
  kept.dir = result.out_dir;
  // The directory belongs to this job until it returns: a second campaign is refused, never
  // mixed in (README, "Outputs").
  const run::OutputLock lock(result.out_dir, o.command.empty() ? "ltsg campaign" : o.command);
  if (OpenCampaignDirectory(sc, o, &kept)) {
    result.complete = true;
    return result;
  }
  // The manifest before anything else: a job stopped here (a full disk) leaves an empty
  // directory, which runs again, or a manifest, which resumes; never files without a manifest.
  const std::string manifest = Manifest(sc, o, kept.retain, kept.format).dump(2) + "\n";
  fs::create_directories(kept.dir);
  WriteFileAtomic((kept.dir / "manifest.json").string(), manifest);
  WriteFileAtomic((kept.dir / "config.resolved.toml").string(), sc.resolved_toml);
  for (const auto& g : o.governors) fs::create_directories(kept.dir / "runs" / g);
  int total = 0, resumed = 0;
  const std::vector<Task> todo = RunsToFly(sc, o, kept, &total, &resumed);

  const ScenarioModel flight(sc);
  const std::size_t finished = RunTasks(
      todo.size(), o.jobs, cancel, resumed, total,
      [&](std::size_t i) {
        record::TrajectoryTable traj;
        const RunRecord r = FlyCase(sc, flight.model(), flight.certificate(), todo[i].gov, o.seed,
                                    todo[i].run, kept.retain == Retain::kFull ? &traj : nullptr,
                                    predictor_model ? &*predictor_model : nullptr, cancel);
        if (kept.full_h5())
          io::WriteStagedTrajectory(kept.Trajectory(r.governor, r.run_index), traj);
        if (kept.full_csv())
          WriteFileAtomic(TrajectoryPath(kept.dir, r.governor, r.run_index).string(),
                          io::TrajectoryCsv(traj));
        // The record is written last: its presence means the run is complete.
        WriteFileAtomic(RecordPath(kept.dir, r.governor, r.run_index).string(),
                        io::RunRecordFileText(r));
      },
      progress);
  result.done = resumed + static_cast<int>(finished);
  result.total = total;
  result.interrupted = result.done < total;
  if (result.interrupted) return result;
  WriteAggregates(sc, o, kept);
  result.complete = true;
  return result;
}

void MergeCampaigns(const std::vector<std::string>& dirs,
                    const std::string& out_dir_given,
                    bool force,
                    const std::string& command) {
  if (dirs.empty()) throw InputError("merge", "", "no campaign directories given");
  const std::string out_dir =
      run::ResolveOutput(out_dir_given, "--out", run::OutputShape::kDirectory);
  const fs::path out(out_dir);
  const run::OutputLock lock(out_dir, command);
  // Where the merge is written: beside out_dir, to replace it in one step, unless the shards
  // live inside it (the --mpi layout), which only this job writes.
  std::error_code ec;
  const fs::path out_abs = fs::weakly_canonical(out, ec);
  bool in_place = false, out_is_shard = false;
  for (const auto& d : dirs) {
    const fs::path d_abs = fs::weakly_canonical(d, ec);
    if (d_abs == out_abs) out_is_shard = true;
    if (d_abs.parent_path() == out_abs) in_place = true;
  }
  if (!force) {
    if (out_is_shard)
      throw InputError(out_dir, "--out",
                       "is one of the shards being merged; merge into a new directory (or pass "
                       "--force to replace the shard by the merge)");
    if (!in_place && fs::exists(out) && !fs::is_empty(out))
      throw InputError(out_dir, "--out",
                       fs::exists(out / "manifest.json")
                           ? "already holds a campaign; merge into a new directory, or pass "
                             "--force to replace it"
                           : "is not empty; merge into a new directory, or pass --force to "
                             "replace its content");
    if (in_place && fs::exists(out / "summary.json"))
      throw InputError(out_dir, "--out",
                       "already holds a merged campaign; pass --force to merge again");
  }
  std::optional<io::StagingDir> staging;
  if (!in_place) staging.emplace(out_dir);
  const fs::path target = in_place ? out : fs::path(staging->path());
  json first;
  std::string first_dir;
  std::vector<RunRecord> all;
  std::set<std::pair<std::uint64_t, std::string>> seen;
  std::set<std::string> shards;
  std::map<std::pair<std::uint64_t, std::string>, std::string> shard_of;
  for (const auto& d : dirs) {
    const json m = ReadJsonFile(fs::path(d) / "manifest.json");
    if (first.is_null()) {
      first = m;
      first_dir = d;
    }
    for (const char* key : {"scenario_hash", "faults_hash", "verification", "max_prediction_steps",
                            "seed", "runs", "governors", "hybrid_rule", "mpc_hash"}) {
      if (!m.contains(key) && !first.contains(key)) continue;
      if (!m.contains(key) || !first.contains(key) || m[key] != first[key])
        throw InputError((fs::path(d) / "manifest.json").string(), key,
                         fmt::format("differs from {} ({} vs {})", first_dir,
                                     m.contains(key) ? m[key].dump() : "missing",
                                     first.contains(key) ? first[key].dump() : "missing"));
    }
    shards.insert(m.value("shard", std::string("?")));
    const auto govs = m["governors"].get<std::vector<std::string>>();
    // A finished shard flown with --retain none keeps its records in results.h5 only (whose runs
    // table is bound by results_sha256).
    const bool records_in_results = !fs::exists(fs::path(d) / "runs") &&
                                    fs::exists(fs::path(d) / "summary.json") &&
                                    fs::exists(fs::path(d) / "results.h5");
    std::vector<RunRecord> shard_records;
    if (records_in_results) {
      const io::ResultsFile results(fs::path(d) / "results.h5");
      for (const io::ResultsRun& run : results.runs()) shard_records.push_back(run.record);
    } else {
      shard_records = ReadAllRecords(d, govs);
    }
    for (auto& r : shard_records) {
      // A record that is not the shard's own (another seed or scenario) is never merged.
      const std::string rec = RecordPath(d, r.governor, r.run_index).string();
      if (r.seed != m["seed"].get<std::uint64_t>())
        throw InputError(rec, "seed",
                         fmt::format("{} in a campaign of seed {}", r.seed, m["seed"].dump()));
      if (r.scenario_hash != m.value("scenario_hash", std::string()))
        throw InputError(rec, "scenario_hash",
                         "differs from the shard's manifest: the directory was mixed");
      if (!seen.insert({r.run_index, r.governor}).second)
        throw InputError(d, fmt::format("run {} ({})", r.run_index, r.governor),
                         "appears in more than one shard");
      fs::create_directories(target / "runs" / r.governor);
      const fs::path src = RecordPath(d, r.governor, r.run_index);
      if (records_in_results) {
        WriteFileAtomic(RecordPath(target, r.governor, r.run_index).string(),
                        io::RunRecordFileText(r));
      } else if (fs::absolute(src) != fs::absolute(RecordPath(target, r.governor, r.run_index))) {
        WriteFileAtomic(RecordPath(target, r.governor, r.run_index).string(), ReadTextFile(src));
        const fs::path traj = TrajectoryPath(d, r.governor, r.run_index);
        if (fs::exists(traj))
          WriteFileAtomic(TrajectoryPath(target, r.governor, r.run_index).string(),
                          ReadTextFile(traj));
      }
      shard_of[{r.run_index, r.governor}] = d;
      all.push_back(std::move(r));
    }
  }
  const int runs = first["runs"].get<int>();
  const auto governors = first["governors"].get<std::vector<std::string>>();
  for (int k = 0; k < runs; ++k)
    for (const auto& g : governors)
      if (!seen.count({static_cast<std::uint64_t>(k), g}))
        throw InputError(out_dir, fmt::format("run {} ({})", k, g),
                         "missing from every shard: run the missing shard (or --resume it) first");
  const Scenario sc =
      config::ParseScenario(ReadTextFile(fs::path(first_dir) / "config.resolved.toml"),
                            (fs::path(first_dir) / "config.resolved.toml").string());
  fs::create_directories(target);
  json m = first;
  m["shard"] = "0/1";
  m["merged_from"] = dirs;
  WriteFileAtomic((target / "manifest.json").string(), m.dump(2) + "\n");
  WriteFileAtomic((target / "config.resolved.toml").string(), sc.resolved_toml);
  // Trajectories kept in results.h5 come from each shard's results.h5 (or, for a shard not yet
  // aggregated, its staged files), checked against the record.
  const bool full_h5 = first.value("retain", std::string()) == "full" &&
                       first.value("format", std::string("csv")) == "h5";
  std::map<std::string, io::ResultsFile> shard_results;
  auto trajectory = [&](const RunRecord& r) -> std::optional<record::TrajectoryTable> {
    const fs::path d = shard_of.at({r.run_index, r.governor});
    if (fs::exists(io::StagedTrajectoryPath(d, r.governor, r.run_index)))
      return StagedTrajectory(d, r);
    auto it = shard_results.find(d.string());
    if (it == shard_results.end())
      it = shard_results.emplace(d.string(), io::ResultsFile(d / "results.h5")).first;
    const long i = it->second.Find(r.governor, r.run_index);
    if (i < 0)
      throw InputError((d / "results.h5").string(),
                       fmt::format("run {} ({})", r.run_index, r.governor), "missing");
    return Checked(it->second.Trajectory(static_cast<std::size_t>(i)), r,
                   (d / "results.h5").string());
  };
  SortRecords(&all, governors);
  io::WriteCampaignAggregates(
      target, sc, SummarizeCampaign(sc, first["seed"].get<std::uint64_t>(), runs, governors, all),
      all, full_h5 ? "full" : first.value("retain", std::string("summary")),
      full_h5 ? io::TrajectorySource(trajectory) : io::TrajectorySource());
  shard_results.clear();
  if (first.value("retain", std::string()) == "none") fs::remove_all(target / "runs");
  if (staging) staging->Commit();
}

std::vector<RunRecord> RerunCase(const std::string& dir_s,
                                 std::uint64_t k,
                                 const std::string& out_given,
                                 bool* identical) {
  const fs::path dir(dir_s);
  // --out holds re-flown runs only: it is locked, and refused when it holds anything else (a
  // campaign, files of the user's).
  const std::string out_dir =
      out_given.empty() ? std::string()
                        : run::ResolveOutput(out_given, "--out", run::OutputShape::kDirectory);
  std::optional<run::OutputLock> out_lock;
  if (!out_dir.empty()) {
    out_lock.emplace(out_dir, "ltsg rerun");
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out_dir, ec)) {
      const std::string name = e.path().filename().string();
      const bool rerun_file = e.is_regular_file() && name.rfind("run_", 0) == 0 &&
                              (name.ends_with(".json") || name.ends_with(".trajectory.csv"));
      if (!rerun_file)
        throw InputError(out_dir, "--out",
                         fmt::format("holds {}, which is not a re-flown run of ltsg rerun (a "
                                     "campaign, or files of yours): choose another --out",
                                     name));
    }
  }
  const json m = ReadJsonFile(dir / "manifest.json");
  const Scenario sc = config::ParseScenario(ReadTextFile(dir / "config.resolved.toml"),
                                            (dir / "config.resolved.toml").string());
  if (m.value("scenario_hash", std::string()) != sc.hash ||
      m.value("faults_hash", std::string()) != sc.faults_hash)
    throw InputError((dir / "config.resolved.toml").string(), "scenario_hash",
                     "does not match manifest.json: the directory was modified, or written by "
                     "an ltsg whose scenario hash covered other keys (see its git_commit)");
  if (k >= m["runs"].get<std::uint64_t>())
    throw InputError("--case", std::to_string(k),
                     fmt::format("the campaign has runs 0 .. {}", m["runs"].get<int>() - 1));
  const ScenarioModel flight(sc);
  const governor::ClosedLoopModel& model = flight.model();
  *identical = true;
  std::optional<learn::PredictorModel> predictor_model;
  if (m.contains("models")) {
    predictor_model = io::ReadModel(m["models"].get<std::string>(), &sc);
    if (m.value("models_sha256", std::string()) !=
        Sha256Hex(ReadTextFile(fs::path(m["models"].get<std::string>()) / "model.json")))
      throw InputError(m["models"].get<std::string>(), "model.json",
                       "differs from the model the campaign was flown with (models_sha256)",
                       ExitCode::kModel);
  }
  // Campaigns written before results.h5 (no "format" in the manifest) hashed the trajectory's
  // CSV text (docs/results.md, "Trajectory hash"): their runs are compared that way.
  const bool csv_hashes = !m.contains("format");
  std::vector<RunRecord> out;
  for (const auto& g : m["governors"].get<std::vector<std::string>>()) {
    record::TrajectoryTable traj;
    RunRecord fresh = FlyCase(sc, model, flight.certificate(), g, m["seed"].get<std::uint64_t>(), k,
                              &traj, predictor_model ? &*predictor_model : nullptr);
    if (csv_hashes) fresh.trajectory_sha256 = Sha256Hex(io::TrajectoryCsv(traj));
    const fs::path stored = RecordPath(dir, g, k);
    if (fs::exists(stored)) {
      *identical = *identical &&
                   DeterministicJson(ReadRunRecord(stored.string())) == DeterministicJson(fresh);
    } else {
      // --retain none: compare with the aggregate row instead (trajectory hash identifies it).
      const std::string csv = ReadTextFile(dir / "runs.csv");
      *identical =
          *identical && csv.find(fmt::format(",{},", fresh.trajectory_sha256)) != std::string::npos;
    }
    if (!out_dir.empty()) {
      fs::create_directories(out_dir);
      WriteFileAtomic(
          (fs::path(out_dir) / fmt::format("run_{:06d}_{}.trajectory.csv", k, g)).string(),
          io::TrajectoryCsv(traj));
      WriteFileAtomic((fs::path(out_dir) / fmt::format("run_{:06d}_{}.json", k, g)).string(),
                      io::RunRecordFileText(fresh));
      if (sc.epoch_value)
        WriteFileAtomic((fs::path(out_dir) / fmt::format("run_{:06d}_{}.oem", k, g)).string(),
                        io::OemText(sc, g, traj));
    }
    out.push_back(std::move(fresh));
  }
  return out;
}

}  // namespace ltsg::run
