// SPDX-License-Identifier: MIT
#include "ltsg/io/campaign.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "io/parallel_internal.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/governor/hybrid_governor.hpp"
#include "ltsg/governor/shift_governor.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/io/output_lock.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/io/sha256.hpp"
#include "ltsg/learn/lstm_predictor.hpp"
#include "ltsg/sim/dispersion.hpp"

namespace ltsg::io {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

// 2: the kept shift's verification (unverified_updates, budget_limited_updates,
// maintenance_updates, extension_steps, update_steps_max). Version 1 records read with zeros.
constexpr int kRecordSchemaVersion = 2;

std::string ReadText(const fs::path& p) { return internal::ReadTextFile(p.string()); }

json Opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
std::optional<double> MaxOrNull(double v) {
  return v > -1e299 ? std::optional<double>(v) : std::nullopt;
}

json StateJson(const State& x) {
  json a = json::array();
  for (int i = 0; i < 6; ++i) a.push_back(x[i]);
  return a;
}

fs::path RecordPath(const fs::path& dir, const std::string& gov, std::uint64_t k) {
  return dir / "runs" / gov / fmt::format("run_{:06d}.json", k);
}
fs::path TrajectoryPath(const fs::path& dir, const std::string& gov, std::uint64_t k) {
  return dir / "runs" / gov / fmt::format("run_{:06d}.trajectory.csv", k);
}

json RecordJson(const RunRecord& r, bool with_timings) {
  json j;
  j["schema_version"] = kRecordSchemaVersion;
  j["run_index"] = r.run_index;
  j["seed"] = r.seed;
  j["governor"] = r.governor;
  j["scenario_hash"] = r.scenario_hash;
  j["draws"] = r.draws;
  j["rejected"] = r.rejected;
  j["relative_state_eci"] = StateJson(r.relative_eci);
  j["deputy_state_eci"] = StateJson(r.deputy_eci);
  j["status"] = r.status;
  j["message"] = r.message;
  j["success"] = r.success;
  j["violations"] = r.violations;
  j["max_h1"] = Opt(r.max_h1);
  j["max_h2_km_s2"] = Opt(r.max_h2_km_s2);
  j["max_h3_km_s"] = Opt(r.max_h3_km_s);
  j["delta_v_km_s"] = r.delta_v_km_s;
  j["dock_time_s"] = Opt(r.dock_time_s);
  j["t_back_initial_s"] = r.t_back_initial_s;
  j["final_distance_km"] = r.final_distance_km;
  j["final_rel_speed_km_s"] = r.final_rel_speed_km_s;
  j["active_updates"] = r.active_updates;
  j["bisection_updates"] = r.bisection_updates;
  j["predictions"] = r.predictions;
  j["prediction_steps"] = r.prediction_steps;
  j["learned_verified"] = r.learned_verified;
  j["learned_rejected"] = r.learned_rejected;
  j["learned_unchanged"] = r.learned_unchanged;
  j["learned_held"] = r.learned_held;
  j["maintenance_updates"] = r.maintenance_updates;
  j["extension_steps"] = r.extension_steps;
  j["unverified_updates"] = r.unverified_updates;
  j["budget_limited_updates"] = r.budget_limited_updates;
  j["update_steps_max"] = r.update_steps_max;
  if (r.extrapolated_verified + r.extrapolated_rejected > 0) {
    j["extrapolated_verified"] = r.extrapolated_verified;
    j["extrapolated_rejected"] = r.extrapolated_rejected;
  }
  if (r.post_capture_violations > 0) j["post_capture_violations"] = r.post_capture_violations;
  j["trajectory_sha256"] = r.trajectory_sha256;
  if (with_timings) {
    j["update_time_sum_s"] = r.update_time_sum_s;
    j["update_time_mean_s"] = r.update_time_mean_s;
    j["update_time_max_s"] = r.update_time_max_s;
    j["inference_time_sum_s"] = r.inference_time_sum_s;
    j["verification_time_sum_s"] = r.verification_time_sum_s;
    j["bisection_time_sum_s"] = r.bisection_time_sum_s;
  }
  return j;
}

std::string Csv(double v) { return fmt::format("{}", v); }
std::string Csv(const std::optional<double>& v) { return v ? Csv(*v) : ""; }

// Aggregates and writes runs.csv, failures.csv and summary.json for the given records.
void WriteAggregates(const fs::path& dir,
                     const Scenario& sc,
                     std::uint64_t seed,
                     int runs,
                     const std::vector<std::string>& governors,
                     std::vector<RunRecord> records) {
  std::sort(records.begin(), records.end(), [&](const RunRecord& a, const RunRecord& b) {
    if (a.run_index != b.run_index) return a.run_index < b.run_index;
    const auto ia = std::find(governors.begin(), governors.end(), a.governor);
    const auto ib = std::find(governors.begin(), governors.end(), b.governor);
    return ia < ib;
  });
  std::string csv =
      "run_index,seed,governor,success,status,violations,max_h1,max_h2_km_s2,max_h3_km_s,"
      "delta_v_km_s,dock_time_s,t_back_initial_s,final_distance_km,final_rel_speed_km_s,"
      "active_updates,bisection_updates,predictions,draws,"
      "rel_x_km,rel_y_km,rel_z_km,rel_vx_km_s,rel_vy_km_s,rel_vz_km_s,trajectory_sha256,"
      "update_time_mean_s,update_time_max_s,unverified_updates,budget_limited_updates,"
      "update_steps_max\n";
  std::string failures = "run_index,governor,status,message\n";
  long drawn = 0, rejected = 0;
  std::set<std::uint64_t> counted;
  for (const auto& r : records) {
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", r.run_index, r.seed,
                       r.governor, r.success ? 1 : 0, r.status, r.violations, Csv(r.max_h1),
                       Csv(r.max_h2_km_s2), Csv(r.max_h3_km_s), Csv(r.delta_v_km_s),
                       Csv(r.dock_time_s), Csv(r.t_back_initial_s), Csv(r.final_distance_km),
                       Csv(r.final_rel_speed_km_s), r.active_updates, r.bisection_updates,
                       r.predictions, r.draws);
    for (int i = 0; i < 6; ++i) csv += fmt::format(",{}", r.relative_eci[i]);
    csv += fmt::format(",{},{},{},{},{},{}\n", r.trajectory_sha256, Csv(r.update_time_mean_s),
                       Csv(r.update_time_max_s), r.unverified_updates, r.budget_limited_updates,
                       r.update_steps_max);
    if (!r.success) {
      std::string msg = r.message;
      std::replace(msg.begin(), msg.end(), '"', '\'');
      failures += fmt::format("{},{},{},\"{}\"\n", r.run_index, r.governor, r.status, msg);
    }
    if (counted.insert(r.run_index).second) {  // the dispersion is per run, not per governor
      drawn += r.draws;
      rejected += r.rejected;
    }
  }
  json summary;
  summary["scenario"] = sc.name;
  summary["scenario_hash"] = sc.hash;
  if (sc.has_faults()) summary["faults_hash"] = sc.faults_hash;
  summary["seed"] = seed;
  summary["runs"] = runs;
  summary["drawn"] = drawn;
  summary["rejected"] = rejected;
  json govs = json::object();
  std::string identity;
  for (const auto& g : governors) {
    int n = 0, ok = 0, viol = 0, active = 0, bisect = 0;
    long verified = 0, rejected_l = 0, unchanged = 0, held = 0, post_capture = 0;
    long extrap_ok = 0, extrap_rejected = 0, unverified = 0, budget_limited = 0, steps_max = 0;
    double dv = 0.0, tsum = 0.0, tmax = 0.0, tinf = 0.0, tver = 0.0, tbis = 0.0;
    std::optional<double> worst_h1, worst_h3;  // largest constraint values over the runs
    auto worst = [](std::optional<double>* w, const std::optional<double>& v) {
      if (v && (!*w || *v > **w)) *w = v;
    };
    for (const auto& r : records) {
      if (r.governor != g) continue;
      ++n;
      ok += r.success ? 1 : 0;
      viol += r.violations;
      dv += r.delta_v_km_s;
      active += r.active_updates;
      bisect += r.bisection_updates;
      tsum += r.update_time_sum_s;
      tmax = std::max(tmax, r.update_time_max_s);
      verified += r.learned_verified;
      rejected_l += r.learned_rejected;
      unchanged += r.learned_unchanged;
      held += r.learned_held;
      extrap_ok += r.extrapolated_verified;
      extrap_rejected += r.extrapolated_rejected;
      post_capture += r.post_capture_violations;
      unverified += r.unverified_updates;
      budget_limited += r.budget_limited_updates;
      steps_max = std::max(steps_max, r.update_steps_max);
      tinf += r.inference_time_sum_s;
      tver += r.verification_time_sum_s;
      tbis += r.bisection_time_sum_s;
      worst(&worst_h1, r.max_h1);
      worst(&worst_h3, r.max_h3_km_s);
      identity += DeterministicJson(r);
    }
    govs[g] = {{"runs", n},
               {"success_rate", n ? static_cast<double>(ok) / n : 0.0},
               {"violations_total", viol},
               {"delta_v_mean_km_s", n ? dv / n : 0.0},
               {"update_time_mean_s", active ? tsum / active : 0.0},
               {"update_time_max_s", tmax},
               {"bisections_avoided", active ? 1.0 - static_cast<double>(bisect) / active : 0.0},
               {"active_updates", active},
               {"bisection_updates", bisect},
               {"learned_verified", verified},
               {"learned_rejected", rejected_l},
               {"learned_unchanged", unchanged},
               {"learned_held", held},
               {"extrapolated_verified", extrap_ok},
               {"extrapolated_rejected", extrap_rejected},
               {"inference_time_mean_s", active ? tinf / active : 0.0},
               {"verification_time_mean_s", active ? tver / active : 0.0},
               {"bisection_time_mean_s", active ? tbis / active : 0.0},
               {"max_h1", worst_h1 ? json(*worst_h1) : json(nullptr)},
               {"max_h3_km_s", worst_h3 ? json(*worst_h3) : json(nullptr)},
               {"fallback_rate", active ? static_cast<double>(bisect) / active : 0.0},
               {"post_capture_violations", post_capture},
               {"unverified_updates", unverified},
               {"budget_limited_updates", budget_limited},
               {"update_steps_max", steps_max},
               {"failures", n - ok}};
  }
  summary["governors"] = govs;
  summary["results_sha256"] = Sha256Hex(identity);  // timings excluded: bit-reproducibility check
  WriteFileAtomic((dir / "runs.csv").string(), csv);
  WriteFileAtomic((dir / "failures.csv").string(), failures);
  WriteFileAtomic((dir / "summary.json").string(), summary.dump(2) + "\n");
}

const char* RetainName(Retain r) {
  return r == Retain::kNone ? "none" : r == Retain::kFull ? "full" : "summary";
}

json Manifest(const Scenario& sc, const CampaignOptions& o, Retain retain) {
  json m = internal::ProgramIdentity();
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
  if (std::find(o.governors.begin(), o.governors.end(), "ltsg") != o.governors.end()) {
    const fs::path models = fs::absolute(o.models_dir.empty() ? DefaultModelDir(sc) : o.models_dir);
    m["models"] = models.lexically_normal().string();
    std::error_code ec;
    m["models_sha256"] =
        fs::exists(models / "model.json", ec) ? Sha256Hex(ReadText(models / "model.json")) : "";
    // The hybrid rule is not in the scenario hash (it does not touch datasets or models), but it
    // decides the L-TSG's runs: resume and merge must not mix two rules.
    m["hybrid_rule"] = fmt::format("n1={} n2={} eps_s={} extrapolate={} near_distance_km={}",
                                   sc.hybrid.n1, sc.hybrid.n2, sc.hybrid.eps_s,
                                   sc.hybrid.extrapolate, sc.phases.near_distance_km);
    // The precision decides the last bits of a prediction, so resume and merge check it; the
    // instruction set (fused multiply-adds) is recorded, not checked: shards may run on
    // different CPUs, at the price of bit identity across them (docs/performance.md).
    m["inference_precision"] = learn::ToString(sc.inference.precision);
    m["inference_isa"] = learn::ToString(sc.inference.isa);
  }
  m["command"] = o.command;
  return m;
}

json ReadJsonFile(const fs::path& p) {
  try {
    return json::parse(ReadText(p));
  } catch (const json::exception& e) {
    throw InputError(p.string(), "", std::string("not valid JSON: ") + e.what());
  }
}

// Checks that an existing directory belongs to the same campaign.
void CheckCompatible(const fs::path& dir, const json& want) {
  const json have = ReadJsonFile(dir / "manifest.json");
  for (const char* key :
       {"scenario_hash", "faults_hash", "verification", "max_prediction_steps", "seed", "runs",
        "governors", "shard", "models_sha256", "hybrid_rule", "inference_precision"}) {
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

void RemoveStaleTemporaries(const fs::path& dir) {
  if (!fs::exists(dir)) return;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.size() > 1 && name[0] == '.' &&
        name.find(".tmp.") != std::string::npos)
      fs::remove(e.path());
  }
}

std::vector<RunRecord> ReadAllRecords(const fs::path& dir,
                                      const std::vector<std::string>& governors) {
  std::vector<RunRecord> out;
  for (const auto& g : governors) {
    const fs::path gdir = dir / "runs" / g;
    if (!fs::exists(gdir)) continue;
    for (const auto& e : fs::directory_iterator(gdir)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("run_", 0) == 0 && e.path().extension() == ".json")
        out.push_back(ReadRunRecord(e.path().string()));
    }
  }
  return out;
}

}  // namespace

void ParseShard(const std::string& text, int* index, int* count) {
  const std::size_t slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t used_i = 0, used_m = 0;
    *index = std::stoi(text.substr(0, slash), &used_i);
    *count = std::stoi(text.substr(slash + 1), &used_m);
    if (used_i != slash || used_m != text.size() - slash - 1) throw std::invalid_argument("junk");
  } catch (const std::exception&) {
    throw InputError("--shard", text, "expected I/M with integers, e.g. 0/4");
  }
  if (*count < 1 || *index < 0 || *index >= *count)
    throw InputError("--shard", text, "expected 0 <= I < M");
}

std::string DeterministicJson(const RunRecord& r) { return RecordJson(r, false).dump(); }

RunRecord ReadRunRecord(const std::string& path) { return ParseRunRecord(ReadText(path), path); }

RunRecord ParseRunRecord(const std::string& text, const std::string& path) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(path, "", "expected a JSON object");
  RunRecord r;
  // Every field is type- and range-checked before conversion: nlohmann's get<> of a float into
  // an integer is undefined behaviour (found by record_fuzzer).
  auto field = [&](const char* key) -> const json& {
    if (!j.contains(key)) throw InputError(path, key, "missing field");
    return j[key];
  };
  auto integer = [&](const char* key, long long lo, long long hi) -> long long {
    const json& v = field(key);
    if (!v.is_number_integer()) throw InputError(path, key, "expected an integer, got " + v.dump());
    if (v.is_number_unsigned() ? v.get<unsigned long long>() > static_cast<unsigned long long>(hi)
                               : (v.get<long long>() < lo || v.get<long long>() > hi))
      throw InputError(path, key, fmt::format("{} is outside [{}, {}]", v.dump(), lo, hi));
    return v.is_number_unsigned() ? static_cast<long long>(v.get<unsigned long long>())
                                  : v.get<long long>();
  };
  auto index = [&](const char* key) -> std::uint64_t {
    const json& v = field(key);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
      throw InputError(path, key, "expected a non-negative integer, got " + v.dump());
    return v.get<std::uint64_t>();
  };
  auto number = [&](const json& v, const char* key) -> double {
    if (!v.is_number()) throw InputError(path, key, "expected a number, got " + v.dump());
    return v.get<double>();
  };
  auto real = [&](const char* key) { return number(field(key), key); };
  auto opt = [&](const char* key) -> std::optional<double> {
    return field(key).is_null() ? std::nullopt : std::optional<double>(real(key));
  };
  auto text_field = [&](const char* key) -> std::string {
    if (!field(key).is_string()) throw InputError(path, key, "expected a string");
    return field(key).get<std::string>();
  };
  auto state = [&](const char* key) -> State {
    const json& v = field(key);
    if (!v.is_array() || v.size() != 6)
      throw InputError(path, key, "expected an array of 6 numbers");
    State x;
    for (std::size_t i = 0; i < 6; ++i) x[static_cast<int>(i)] = number(v[i], key);
    return x;
  };
  constexpr long long kIntMax = std::numeric_limits<int>::max();
  constexpr long long kLongMax = std::numeric_limits<long>::max();
  const long long version = integer("schema_version", 0, kIntMax);
  if (version != 1 && version != kRecordSchemaVersion)
    throw InputError(path, "schema_version",
                     "unsupported version " + field("schema_version").dump());
  r.run_index = index("run_index");
  r.seed = index("seed");
  r.governor = text_field("governor");
  if (version >= 2) r.scenario_hash = text_field("scenario_hash");
  r.draws = static_cast<int>(integer("draws", 0, kIntMax));
  r.rejected = static_cast<int>(integer("rejected", 0, kIntMax));
  r.relative_eci = state("relative_state_eci");
  r.deputy_eci = state("deputy_state_eci");
  r.status = text_field("status");
  r.message = text_field("message");
  if (!field("success").is_boolean()) throw InputError(path, "success", "expected a boolean");
  r.success = field("success").get<bool>();
  r.violations = static_cast<int>(integer("violations", 0, kIntMax));
  r.max_h1 = opt("max_h1");
  r.max_h2_km_s2 = opt("max_h2_km_s2");
  r.max_h3_km_s = opt("max_h3_km_s");
  r.delta_v_km_s = real("delta_v_km_s");
  r.dock_time_s = opt("dock_time_s");
  r.t_back_initial_s = real("t_back_initial_s");
  r.final_distance_km = real("final_distance_km");
  r.final_rel_speed_km_s = real("final_rel_speed_km_s");
  r.active_updates = static_cast<int>(integer("active_updates", 0, kIntMax));
  r.bisection_updates = static_cast<int>(integer("bisection_updates", 0, kIntMax));
  r.predictions = static_cast<long>(integer("predictions", 0, kLongMax));
  r.prediction_steps = static_cast<long>(integer("prediction_steps", 0, kLongMax));
  r.trajectory_sha256 = text_field("trajectory_sha256");
  r.update_time_sum_s = real("update_time_sum_s");
  r.update_time_mean_s = real("update_time_mean_s");
  r.update_time_max_s = real("update_time_max_s");
  // Hybrid-governor fields (absent in records of the bisection TSG written before them).
  auto count_or_zero = [&](const char* key) {
    return j.contains(key) ? static_cast<long>(integer(key, 0, kLongMax)) : 0L;
  };
  auto real_or_zero = [&](const char* key) { return j.contains(key) ? real(key) : 0.0; };
  r.learned_verified = count_or_zero("learned_verified");
  r.learned_rejected = count_or_zero("learned_rejected");
  r.learned_unchanged = count_or_zero("learned_unchanged");
  r.learned_held = count_or_zero("learned_held");
  r.maintenance_updates = static_cast<int>(count_or_zero("maintenance_updates"));
  r.extension_steps = count_or_zero("extension_steps");
  r.unverified_updates = static_cast<int>(count_or_zero("unverified_updates"));
  r.budget_limited_updates = static_cast<int>(count_or_zero("budget_limited_updates"));
  r.update_steps_max = count_or_zero("update_steps_max");
  r.extrapolated_verified = count_or_zero("extrapolated_verified");
  r.extrapolated_rejected = count_or_zero("extrapolated_rejected");
  r.post_capture_violations = j.contains("post_capture_violations")
                                  ? static_cast<int>(integer("post_capture_violations", 0, kIntMax))
                                  : 0;
  r.inference_time_sum_s = real_or_zero("inference_time_sum_s");
  r.verification_time_sum_s = real_or_zero("verification_time_sum_s");
  r.bisection_time_sum_s = real_or_zero("bisection_time_sum_s");
  return r;
}

RunRecord FlyCase(const Scenario& sc,
                  const governor::ClosedLoopModel& model,
                  const governor::TerminalCertificate* certificate,
                  const std::string& gov_name,
                  std::uint64_t seed,
                  std::uint64_t run_index,
                  std::string* trajectory_csv,
                  const learn::PredictorModel* predictor_model) {
  const sim::DispersedStart d =
      sim::DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion, sc.tsg, seed, run_index);
  if (!d.accepted) {
    throw InputError(sc.source, "dispersion.max_draws",
                     fmt::format("no feasible dispersed start for run {} of seed {} in {} draws",
                                 run_index, seed, d.draws));
  }
  governor::TsgGovernor tsg(model, sc.tsg, certificate);
  std::unique_ptr<learn::LstmPredictor> predictor;
  std::unique_ptr<governor::HybridGovernor> hybrid;
  governor::ShiftGovernor* gov = nullptr;
  if (gov_name == "tsg") {
    gov = &tsg;
  } else if (gov_name == "ltsg") {
    if (predictor_model == nullptr)
      throw std::invalid_argument("FlyCase: ltsg needs a predictor model");
    predictor = std::make_unique<learn::LstmPredictor>(*predictor_model, sc.inference);
    hybrid = std::make_unique<governor::HybridGovernor>(model, *predictor, HybridOptionsOf(sc),
                                                        certificate);
    gov = hybrid.get();
  } else if (gov_name != "none") {
    throw InputError("--governor", gov_name, "unknown governor (available: tsg, ltsg, none)");
  }
  const sim::MissionResult m =
      sim::RunMission(model, gov, d.deputy_eci, MissionOptionsOf(sc, seed, run_index));
  RunRecord r;
  r.run_index = run_index;
  r.seed = seed;
  r.governor = gov_name;
  r.scenario_hash = sc.hash;
  r.draws = d.draws;
  r.rejected = d.rejected;
  r.relative_eci = d.relative_eci;
  r.deputy_eci = m.initial_deputy;
  r.status = sim::ToString(m.status);
  r.message = m.message;
  r.success = m.success;
  r.violations = m.violations;
  r.max_h1 = MaxOrNull(m.max_h1);
  r.max_h2_km_s2 = MaxOrNull(m.max_h2_km_s2);
  r.max_h3_km_s = MaxOrNull(m.max_h3_km_s);
  r.delta_v_km_s = m.delta_v_km_s;
  r.dock_time_s = m.dock_time_s;
  r.t_back_initial_s = m.t_back_initial_s;
  r.final_distance_km = m.final_distance_km;
  r.final_rel_speed_km_s = m.final_rel_speed_km_s;
  r.active_updates = m.active_updates;
  r.bisection_updates = m.bisection_updates;
  r.predictions = m.predictions;
  r.prediction_steps = m.prediction_steps;
  r.learned_verified = m.learned_verified;
  r.learned_rejected = m.learned_rejected;
  r.learned_unchanged = m.learned_unchanged;
  r.learned_held = m.learned_held;
  r.extrapolated_verified = m.extrapolated_verified;
  r.extrapolated_rejected = m.extrapolated_rejected;
  r.post_capture_violations = m.post_capture_violations;
  r.maintenance_updates = m.maintenance_updates;
  r.extension_steps = m.extension_steps;
  r.unverified_updates = m.unverified_updates;
  r.budget_limited_updates = m.budget_limited_updates;
  r.update_steps_max = m.update_steps_max;
  r.inference_time_sum_s = m.inference_time_s;
  r.verification_time_sum_s = m.verification_time_s;
  r.bisection_time_sum_s = m.bisection_time_s;
  const std::string csv = TrajectoryCsv(m);
  r.trajectory_sha256 = Sha256Hex(csv);
  for (const auto& u : m.updates) r.update_time_sum_s += u.time_s;
  r.update_time_mean_s = m.update_time_mean_s;
  r.update_time_max_s = m.update_time_max_s;
  if (trajectory_csv != nullptr) *trajectory_csv = csv;
  return r;
}

CampaignResult RunCampaign(const Scenario& sc,
                           const CampaignOptions& o,
                           const std::function<void(const CampaignProgress&)>& progress,
                           const std::atomic<bool>* cancel) {
  if (o.runs < 1) throw InputError("--runs", std::to_string(o.runs), "must be >= 1");
  if (o.governors.empty()) throw InputError("--governor", "", "at least one governor");
  for (const auto& g : o.governors)
    if (g != "tsg" && g != "ltsg" && g != "none")
      throw InputError("--governor", g, "unknown governor (available: tsg, ltsg, none)");
  std::optional<learn::PredictorModel> predictor_model;
  if (std::find(o.governors.begin(), o.governors.end(), "ltsg") != o.governors.end())
    predictor_model = ReadModel(o.models_dir.empty() ? DefaultModelDir(sc) : o.models_dir, &sc);
  const fs::path dir(o.out_dir);
  // The directory belongs to this job until it returns: a second campaign is refused, never
  // mixed in (README, "Outputs").
  const OutputLock lock(o.out_dir, o.command.empty() ? "ltsg campaign" : o.command);
  Retain retain = o.retain.value_or(Retain::kSummary);
  if (fs::exists(dir / "manifest.json")) {
    if (!o.resume)
      throw InputError(o.out_dir, "--out",
                       "already holds a campaign; pass --resume to continue it, or a new --out");
    const json have = ReadJsonFile(dir / "manifest.json");
    const std::string kept = have.value("retain", std::string("summary"));
    if (o.retain && kept != RetainName(*o.retain))
      throw InputError((dir / "manifest.json").string(), "--retain",
                       fmt::format("the campaign keeps \"{}\" and its runs so far were kept that "
                                   "way; resume without --retain (or with --retain {})",
                                   kept, kept));
    retain = kept == "none" ? Retain::kNone : kept == "full" ? Retain::kFull : Retain::kSummary;
    CheckCompatible(dir, Manifest(sc, o, retain));
    RemoveStaleTemporaries(dir);
    if (fs::exists(dir / "summary.json")) {  // written last: the campaign is complete
      CampaignResult done;
      done.complete = true;
      done.out_dir = o.out_dir;
      return done;
    }
  } else if (fs::exists(dir) && !fs::is_empty(dir)) {
    throw InputError(o.out_dir, "--out",
                     "holds other files and no campaign manifest; choose an empty or new --out");
  }
  const json manifest = Manifest(sc, o, retain);
  for (const auto& g : o.governors) fs::create_directories(dir / "runs" / g);
  WriteFileAtomic((dir / "manifest.json").string(), manifest.dump(2) + "\n");
  WriteFileAtomic((dir / "config.resolved.toml").string(), sc.resolved_toml);

  struct Task {
    std::uint64_t run;
    std::string gov;
  };
  std::vector<Task> todo;
  int total = 0, resumed = 0;
  for (int k = o.shard_index; k < o.runs; k += o.shard_count) {
    for (const auto& g : o.governors) {
      ++total;
      const fs::path rec = RecordPath(dir, g, static_cast<std::uint64_t>(k));
      if (fs::exists(rec)) {
        // Every record kept must be one of this campaign's: same seed, scenario, governor and
        // run index as its path says (a record of another campaign is never aggregated).
        const RunRecord r = ReadRunRecord(rec.string());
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
                                       r.seed, r.scenario_hash.substr(0, 12), r.governor,
                                       r.run_index, o.seed, sc.hash.substr(0, 12)));
        if (retain == Retain::kFull && !fs::exists(TrajectoryPath(dir, g, r.run_index)))
          throw InputError(rec.string(), "--retain",
                           "the campaign keeps full trajectories but this run's is missing");
        ++resumed;
      } else {
        todo.push_back({static_cast<std::uint64_t>(k), g});
      }
    }
  }

  const governor::ClosedLoopModel model =
      GovernorModelOf(sc, governor::ClosedLoopModel(sc.chief, sc.closed_loop));
  std::unique_ptr<governor::TerminalCertificate> cert;
  if (sc.tsg.verification == governor::Verification::kCertified)
    cert = std::make_unique<governor::TerminalCertificate>(model, sc.certificate);

  const std::size_t finished = internal::RunTasks(
      todo.size(), o.jobs, cancel, resumed, total,
      [&](std::size_t i) {
        std::string traj;
        const RunRecord r = FlyCase(sc, model, cert.get(), todo[i].gov, o.seed, todo[i].run,
                                    retain == Retain::kFull ? &traj : nullptr,
                                    predictor_model ? &*predictor_model : nullptr);
        if (retain == Retain::kFull)
          WriteFileAtomic(TrajectoryPath(dir, r.governor, r.run_index).string(), traj);
        // The record is written last: its presence means the run is complete.
        WriteFileAtomic(RecordPath(dir, r.governor, r.run_index).string(),
                        RecordJson(r, true).dump(2) + "\n");
      },
      progress);
  const int done = resumed + static_cast<int>(finished);

  CampaignResult result;
  result.out_dir = o.out_dir;
  result.done = done;
  result.total = total;
  result.interrupted = done < total;
  if (result.interrupted) return result;
  std::vector<RunRecord> records = ReadAllRecords(dir, o.governors);
  // Keep only this shard's records (a shared directory may hold other ranks' runs).
  records.erase(std::remove_if(records.begin(), records.end(),
                               [&](const RunRecord& r) {
                                 return static_cast<int>(r.run_index % static_cast<std::uint64_t>(
                                                                           o.shard_count)) !=
                                            o.shard_index ||
                                        r.run_index >= static_cast<std::uint64_t>(o.runs);
                               }),
                records.end());
  WriteAggregates(dir, sc, o.seed, o.runs, o.governors, records);
  if (retain == Retain::kNone) {
    for (const auto& g : o.governors) fs::remove_all(dir / "runs" / g);
    std::error_code ec;
    fs::remove(dir / "runs", ec);  // only if no other governor's records remain
  }
  result.complete = true;
  return result;
}

void MergeCampaigns(const std::vector<std::string>& dirs,
                    const std::string& out_dir,
                    bool force,
                    const std::string& command) {
  if (dirs.empty()) throw InputError("merge", "", "no campaign directories given");
  const fs::path out(out_dir);
  const OutputLock lock(out_dir, command);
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
  std::optional<StagingDir> staging;
  if (!in_place) staging.emplace(out_dir);
  const fs::path target = in_place ? out : fs::path(staging->path());
  json first;
  std::string first_dir;
  std::vector<RunRecord> all;
  std::set<std::pair<std::uint64_t, std::string>> seen;
  std::set<std::string> shards;
  for (const auto& d : dirs) {
    const json m = ReadJsonFile(fs::path(d) / "manifest.json");
    if (first.is_null()) {
      first = m;
      first_dir = d;
    }
    for (const char* key : {"scenario_hash", "faults_hash", "verification", "max_prediction_steps",
                            "seed", "runs", "governors", "hybrid_rule"}) {
      if (!m.contains(key) && !first.contains(key)) continue;
      if (!m.contains(key) || !first.contains(key) || m[key] != first[key])
        throw InputError((fs::path(d) / "manifest.json").string(), key,
                         fmt::format("differs from {} ({} vs {})", first_dir,
                                     m.contains(key) ? m[key].dump() : "missing",
                                     first.contains(key) ? first[key].dump() : "missing"));
    }
    shards.insert(m.value("shard", std::string("?")));
    const auto govs = m["governors"].get<std::vector<std::string>>();
    for (auto& r : ReadAllRecords(d, govs)) {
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
      if (fs::absolute(src) != fs::absolute(RecordPath(target, r.governor, r.run_index))) {
        WriteFileAtomic(RecordPath(target, r.governor, r.run_index).string(), ReadText(src));
        const fs::path traj = TrajectoryPath(d, r.governor, r.run_index);
        if (fs::exists(traj))
          WriteFileAtomic(TrajectoryPath(target, r.governor, r.run_index).string(), ReadText(traj));
      }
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
  const Scenario sc = ParseScenario(ReadText(fs::path(first_dir) / "config.resolved.toml"),
                                    (fs::path(first_dir) / "config.resolved.toml").string());
  fs::create_directories(target);
  json m = first;
  m["shard"] = "0/1";
  m["merged_from"] = dirs;
  WriteFileAtomic((target / "manifest.json").string(), m.dump(2) + "\n");
  WriteFileAtomic((target / "config.resolved.toml").string(), sc.resolved_toml);
  WriteAggregates(target, sc, first["seed"].get<std::uint64_t>(), runs, governors, all);
  if (staging) staging->Commit();
}

std::vector<RunRecord> RerunCase(const std::string& dir_s,
                                 std::uint64_t k,
                                 const std::string& out_dir,
                                 bool* identical) {
  const fs::path dir(dir_s);
  const json m = ReadJsonFile(dir / "manifest.json");
  const Scenario sc = ParseScenario(ReadText(dir / "config.resolved.toml"),
                                    (dir / "config.resolved.toml").string());
  if (m.value("scenario_hash", std::string()) != sc.hash ||
      m.value("faults_hash", std::string()) != sc.faults_hash)
    throw InputError((dir / "config.resolved.toml").string(), "scenario_hash",
                     "does not match manifest.json: the directory was modified, or written by "
                     "an ltsg whose scenario hash covered other keys (see its git_commit)");
  if (k >= m["runs"].get<std::uint64_t>())
    throw InputError("--case", std::to_string(k),
                     fmt::format("the campaign has runs 0 .. {}", m["runs"].get<int>() - 1));
  const governor::ClosedLoopModel model =
      GovernorModelOf(sc, governor::ClosedLoopModel(sc.chief, sc.closed_loop));
  std::unique_ptr<governor::TerminalCertificate> cert;
  if (sc.tsg.verification == governor::Verification::kCertified)
    cert = std::make_unique<governor::TerminalCertificate>(model, sc.certificate);
  *identical = true;
  std::optional<learn::PredictorModel> predictor_model;
  if (m.contains("models")) {
    predictor_model = ReadModel(m["models"].get<std::string>(), &sc);
    if (m.value("models_sha256", std::string()) !=
        Sha256Hex(ReadText(fs::path(m["models"].get<std::string>()) / "model.json")))
      throw InputError(m["models"].get<std::string>(), "model.json",
                       "differs from the model the campaign was flown with (models_sha256)",
                       ExitCode::kModel);
  }
  std::vector<RunRecord> out;
  for (const auto& g : m["governors"].get<std::vector<std::string>>()) {
    std::string traj;
    RunRecord fresh = FlyCase(sc, model, cert.get(), g, m["seed"].get<std::uint64_t>(), k, &traj,
                              predictor_model ? &*predictor_model : nullptr);
    const fs::path stored = RecordPath(dir, g, k);
    if (fs::exists(stored)) {
      *identical = *identical &&
                   DeterministicJson(ReadRunRecord(stored.string())) == DeterministicJson(fresh);
    } else {
      // --retain none: compare with the aggregate row instead (trajectory hash identifies it).
      const std::string csv = ReadText(dir / "runs.csv");
      *identical =
          *identical && csv.find(fmt::format(",{},", fresh.trajectory_sha256)) != std::string::npos;
    }
    if (!out_dir.empty()) {
      fs::create_directories(out_dir);
      WriteFileAtomic(
          (fs::path(out_dir) / fmt::format("run_{:06d}_{}.trajectory.csv", k, g)).string(), traj);
      WriteFileAtomic((fs::path(out_dir) / fmt::format("run_{:06d}_{}.json", k, g)).string(),
                      RecordJson(fresh, true).dump(2) + "\n");
    }
    out.push_back(std::move(fresh));
  }
  return out;
}

}  // namespace ltsg::io
