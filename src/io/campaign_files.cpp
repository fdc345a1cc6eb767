// SPDX-License-Identifier: MIT
#include "ltsg/io/campaign_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>

#include "ltsg/common/errors.hpp"
#include "ltsg/common/statistics.hpp"
#include "ltsg/digest/sha256.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/io/results_file.hpp"

namespace ltsg::io {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

constexpr const char* kRecordChecksumKey = "record_sha256";

// 2: the kept shift's verification (unverified_updates, budget_limited_updates,
// maintenance_updates, extension_steps, update_steps_max). 3: every counter of the metrics table
// (sim::CounterFields). Counters a record of an older version lacks read as 0.
constexpr int kRecordSchemaVersion = 3;
// Counters every record has had since version 1: missing means a damaged record.
constexpr std::array<std::string_view, 5> kRequiredCounters = {
    "violations", "active_updates", "bisection_updates", "predictions", "prediction_steps"};

std::string ReadText(const fs::path& p) { return ReadTextFile(p.string()); }

json Opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
json StateJson(const State& x) {
  json a = json::array();
  for (int i = 0; i < 6; ++i) a.push_back(x[i]);
  return a;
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
  j["max_h1"] = Opt(r.max_h1);
  j["max_h2_km_s2"] = Opt(r.max_h2_km_s2);
  j["max_h3_km_s"] = Opt(r.max_h3_km_s);
  j["delta_v_km_s"] = r.delta_v_km_s;
  j["dock_time_s"] = Opt(r.dock_time_s);
  j["t_back_initial_s"] = r.t_back_initial_s;
  j["final_distance_km"] = r.final_distance_km;
  j["final_rel_speed_km_s"] = r.final_rel_speed_km_s;
  for (const sim::CounterField& f : sim::CounterFields())
    if (!f.omit_when_zero || r.*f.member != 0) j[f.name] = r.*f.member;
  j["trajectory_sha256"] = r.trajectory_sha256;
  if (with_timings) {
    j["update_time_sum_s"] = r.update_time_sum_s;
    j["update_time_mean_s"] = r.update_time_mean_s;
    j["update_time_max_s"] = r.update_time_max_s;
    j["inference_time_sum_s"] = r.inference_time_sum_s;
    j["verification_time_sum_s"] = r.verification_time_sum_s;
    j["bisection_time_sum_s"] = r.bisection_time_sum_s;
    json h = json::array();
    for (const auto& [i, n] : r.update_time_histogram.bins()) h.push_back(json::array({i, n}));
    j["update_time_histogram"] = h;  // [bin, count]: LogHistogram's bins
  }
  return j;
}

std::string Csv(double v) { return fmt::format("{}", v); }
std::string Csv(const std::optional<double>& v) { return v ? Csv(*v) : ""; }

}  // namespace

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

std::filesystem::path RecordPath(const std::filesystem::path& dir,
                                 const std::string& gov,
                                 std::uint64_t k) {
  return dir / "runs" / gov / fmt::format("run_{:06d}.json", k);
}
std::filesystem::path TrajectoryPath(const std::filesystem::path& dir,
                                     const std::string& gov,
                                     std::uint64_t k) {
  return dir / "runs" / gov / fmt::format("run_{:06d}.trajectory.csv", k);
}

// The checksum of a record file's content: SHA-256 of its JSON with keys sorted, without the
// checksum itself (independent of key order and number spelling).
std::string RecordChecksum(nlohmann::json j) {
  j.erase(kRecordChecksumKey);
  return digest::Sha256Hex(j.dump());
}

std::string RunRecordFileText(const RunRecord& r) {
  json j = RecordJson(r, true);
  j[kRecordChecksumKey] = RecordChecksum(nlohmann::json::parse(j.dump()));
  return j.dump(2) + "\n";
}

std::string DeterministicJson(const RunRecord& r) { return RecordJson(r, false).dump(); }

RunRecord ReadRunRecord(const std::string& path, bool require_checksum) {
  return ParseRunRecord(ReadText(path), path, require_checksum);
}

RunRecord ParseRunRecord(const std::string& text, const std::string& path, bool require_checksum) {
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
  if (version < 1 || version > kRecordSchemaVersion)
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
  r.max_h1 = opt("max_h1");
  r.max_h2_km_s2 = opt("max_h2_km_s2");
  r.max_h3_km_s = opt("max_h3_km_s");
  r.delta_v_km_s = real("delta_v_km_s");
  r.dock_time_s = opt("dock_time_s");
  r.t_back_initial_s = real("t_back_initial_s");
  r.final_distance_km = real("final_distance_km");
  r.final_rel_speed_km_s = real("final_rel_speed_km_s");
  r.trajectory_sha256 = text_field("trajectory_sha256");
  r.update_time_sum_s = real("update_time_sum_s");
  r.update_time_mean_s = real("update_time_mean_s");
  r.update_time_max_s = real("update_time_max_s");
  for (const sim::CounterField& f : sim::CounterFields()) {
    const bool required = std::find(kRequiredCounters.begin(), kRequiredCounters.end(),
                                    std::string_view(f.name)) != kRequiredCounters.end();
    if (required || j.contains(f.name))
      r.*f.member = static_cast<long>(integer(f.name, 0, kLongMax));
  }
  auto real_or_zero = [&](const char* key) { return j.contains(key) ? real(key) : 0.0; };
  r.inference_time_sum_s = real_or_zero("inference_time_sum_s");
  r.verification_time_sum_s = real_or_zero("verification_time_sum_s");
  r.bisection_time_sum_s = real_or_zero("bisection_time_sum_s");
  if (j.contains("update_time_histogram")) {  // since results.h5; older records have none
    const json& h = j["update_time_histogram"];
    if (!h.is_array()) throw InputError(path, "update_time_histogram", "expected an array");
    for (const json& b : h) {
      if (!b.is_array() || b.size() != 2 || !b[0].is_number_integer() ||
          !b[1].is_number_integer() || b[0].get<long long>() < 0 ||
          b[0].get<long long>() >= LogHistogram::kBins || b[1].get<long long>() < 0 ||
          b[1].get<long long>() > kLongMax)
        throw InputError(path, "update_time_histogram",
                         fmt::format("expected [bin, count] pairs with 0 <= bin < {} and count "
                                     ">= 0, got {}",
                                     LogHistogram::kBins, b.dump()));
      r.update_time_histogram.SetBin(static_cast<int>(b[0].get<long long>()),
                                     static_cast<long>(b[1].get<long long>()));
    }
  }
  // Checked last: a field out of range is reported as such first.
  if (j.contains(kRecordChecksumKey)) {
    const std::string want = RecordChecksum(nlohmann::json::parse(text));
    if (!j[kRecordChecksumKey].is_string() || j[kRecordChecksumKey].get<std::string>() != want)
      throw InputError(path, kRecordChecksumKey,
                       "does not match the record's content: the record was edited or damaged; "
                       "delete it (the run is flown again on --resume) or use a new --out");
  } else if (require_checksum) {
    throw InputError(path, kRecordChecksumKey,
                     "missing: the record was written by an ltsg before records carried a "
                     "checksum, or edited; delete it (the run is flown again on --resume) or use "
                     "a new --out");
  }
  return r;
}

// Aggregates and writes results.h5, runs.csv, failures.csv and summary.json.
void WriteCampaignAggregates(const std::filesystem::path& dir,
                             const Scenario& sc,
                             std::uint64_t seed,
                             int runs,
                             const std::vector<std::string>& governors,
                             std::vector<RunRecord> records,
                             const std::string& retain,
                             const TrajectorySource& trajectories) {
  std::sort(records.begin(), records.end(), [&](const RunRecord& a, const RunRecord& b) {
    if (a.run_index != b.run_index) return a.run_index < b.run_index;
    const auto ia = std::find(governors.begin(), governors.end(), a.governor);
    const auto ib = std::find(governors.begin(), governors.end(), b.governor);
    return ia < ib;
  });
  std::string csv =
      "run_index,seed,governor,success,status,max_h1,max_h2_km_s2,max_h3_km_s,delta_v_km_s,"
      "dock_time_s,t_back_initial_s,final_distance_km,final_rel_speed_km_s,draws,"
      "rel_x_km,rel_y_km,rel_z_km,rel_vx_km_s,rel_vy_km_s,rel_vz_km_s,trajectory_sha256,"
      "update_time_mean_s,update_time_max_s";
  for (const sim::CounterField& f : sim::CounterFields()) csv += fmt::format(",{}", f.name);
  csv += "\n";
  std::string failures = "run_index,governor,status,message\n";
  long drawn = 0, rejected = 0;
  std::set<std::uint64_t> counted;
  for (const auto& r : records) {
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}", r.run_index, r.seed, r.governor,
                       r.success ? 1 : 0, r.status, Csv(r.max_h1), Csv(r.max_h2_km_s2),
                       Csv(r.max_h3_km_s), Csv(r.delta_v_km_s), Csv(r.dock_time_s),
                       Csv(r.t_back_initial_s), Csv(r.final_distance_km),
                       Csv(r.final_rel_speed_km_s), r.draws);
    for (int i = 0; i < 6; ++i) csv += fmt::format(",{}", r.relative_eci[i]);
    csv += fmt::format(",{},{},{}", r.trajectory_sha256, Csv(r.update_time_mean_s),
                       Csv(r.update_time_max_s));
    for (const sim::CounterField& f : sim::CounterFields()) csv += fmt::format(",{}", r.*f.member);
    csv += "\n";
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
  for (const auto& g : governors) {
    int n = 0, ok = 0;
    sim::MissionCounters total;
    double dv = 0.0, tsum = 0.0, tmax = 0.0, tinf = 0.0, tver = 0.0, tbis = 0.0;
    std::optional<double> worst_h1, worst_h3;  // largest constraint values over the runs
    auto worst = [](std::optional<double>* w, const std::optional<double>& v) {
      if (v && (!*w || *v > **w)) *w = v;
    };
    std::vector<double> dvs, tmeans, tmaxes;  // per run: the percentiles' samples
    LogHistogram every_update;                // every active update of every run
    for (const auto& r : records) {
      if (r.governor != g) continue;
      ++n;
      ok += r.success ? 1 : 0;
      dvs.push_back(r.delta_v_km_s);
      if (r.active_updates > 0) {
        tmeans.push_back(r.update_time_mean_s);
        tmaxes.push_back(r.update_time_max_s);
      }
      total += r;
      dv += r.delta_v_km_s;
      tsum += r.update_time_sum_s;
      tmax = std::max(tmax, r.update_time_max_s);
      tinf += r.inference_time_sum_s;
      tver += r.verification_time_sum_s;
      tbis += r.bisection_time_sum_s;
      every_update += r.update_time_histogram;
      worst(&worst_h1, r.max_h1);
      worst(&worst_h3, r.max_h3_km_s);
    }
    const double active = static_cast<double>(total.active_updates);
    const double bisect = static_cast<double>(total.bisection_updates);
    json gj = {{"runs", n},
               {"success_rate", n ? static_cast<double>(ok) / n : 0.0},
               {"failures", n - ok},
               {"violations_total", total.violations},
               {"delta_v_mean_km_s", n ? dv / n : 0.0},
               {"update_time_mean_s", active > 0 ? tsum / active : 0.0},
               {"update_time_max_s", tmax},
               {"bisections_avoided", active > 0 ? 1.0 - bisect / active : 0.0},
               {"fallback_rate", active > 0 ? bisect / active : 0.0},
               {"inference_time_mean_s", active > 0 ? tinf / active : 0.0},
               {"verification_time_mean_s", active > 0 ? tver / active : 0.0},
               {"bisection_time_mean_s", active > 0 ? tbis / active : 0.0},
               {"max_h1", worst_h1 ? json(*worst_h1) : json(nullptr)},
               {"max_h3_km_s", worst_h3 ? json(*worst_h3) : json(nullptr)}};
    for (const sim::CounterField& f : sim::CounterFields()) gj[f.name] = total.*f.member;
    // Spread (docs/campaigns.md, "Summary statistics"): over runs; update times are each run's
    // mean and worst update (wall clock, not part of results_sha256).
    const auto [wlo, whi] = WilsonInterval(ok, n);
    gj["successes"] = ok;
    gj["success_rate_wilson95"] = {wlo, whi};
    auto percentiles = [](const std::vector<double>& v) {
      if (v.empty()) return json(nullptr);
      return json{{"p50", Percentile(v, 0.50)},
                  {"p95", Percentile(v, 0.95)},
                  {"p99", Percentile(v, 0.99)},
                  {"max", Percentile(v, 1.0)}};
    };
    gj["delta_v_km_s_percentiles"] = percentiles(dvs);
    gj["update_time_mean_s_percentiles"] = percentiles(tmeans);
    gj["update_time_max_s_percentiles"] = percentiles(tmaxes);
    // Over every active update (1 % bins; the maximum is exact). Null when the records hold no
    // histogram (written by an older ltsg).
    if (every_update.count() > 0 && every_update.count() == total.active_updates) {
      gj["update_time_s_percentiles"] = {{"p50", every_update.Quantile(0.50)},
                                         {"p95", every_update.Quantile(0.95)},
                                         {"p99", every_update.Quantile(0.99)},
                                         {"max", tmax}};
    } else {
      gj["update_time_s_percentiles"] = nullptr;
    }
    govs[g] = gj;
  }
  summary["governors"] = govs;
  summary["results_sha256"] = ResultsSha256(records, governors);
  ResultsInfo info;
  info.kind = "campaign";
  info.scenario = sc.name;
  info.scenario_hash = sc.hash;
  info.seed = seed;
  info.runs = runs;
  info.governors = governors;
  info.mu_km3_s2 = sc.closed_loop.mu_km3_s2;
  info.results_sha256 = summary["results_sha256"].get<std::string>();
  info.retain = retain;
  {
    ResultsWriter h5(dir / "results.h5", info);
    for (const auto& r : records) {
      const std::optional<TrajectoryTable> t =
          trajectories ? trajectories(r) : std::optional<TrajectoryTable>();
      h5.Add(r, t ? &*t : nullptr);
    }
    h5.Commit();
  }
  WriteFileAtomic((dir / "runs.csv").string(), csv);
  WriteFileAtomic((dir / "failures.csv").string(), failures);
  WriteFileAtomic((dir / "summary.json").string(), summary.dump(2) + "\n");
}

void RemoveStaleTemporaries(const std::filesystem::path& dir) {
  if (!fs::exists(dir)) return;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.size() > 1 && name[0] == '.' &&
        name.find(".tmp.") != std::string::npos)
      fs::remove(e.path());
  }
}

std::string ResultsSha256(const std::vector<RunRecord>& records,
                          const std::vector<std::string>& governors) {
  digest::Sha256 h;
  for (const auto& g : governors)
    for (const auto& r : records)
      if (r.governor == g) h.Update(DeterministicJson(r));
  return h.HexDigest();
}

std::vector<RunRecord> ReadAllRecords(const std::filesystem::path& dir,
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

}  // namespace ltsg::io
