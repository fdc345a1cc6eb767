// SPDX-License-Identifier: MIT
#include "ltsg/io/run_record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <nlohmann/json.hpp>

#include "io/json_read.hpp"
#include "io/outcome_io.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/digest/sha256.hpp"
#include "ltsg/io/files.hpp"

namespace ltsg::io {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using internal::OutcomeSelection;

constexpr const char* kRecordChecksumKey = "record_sha256";

// 2: the kept shift's verification (unverified_updates, budget_limited_updates,
// maintenance_updates, extension_steps, update_steps_max). 3: every counter of the metrics table
// (sim::CounterFields). Fields a record of an older version lacks read as their defaults.
constexpr int kRecordSchemaVersion = 3;

constexpr OutcomeSelection kDeterministic{sim::kInRecord, false, true};
constexpr OutcomeSelection kWallClock{sim::kInRecord, true};

json StateJson(const State& x) {
  json a = json::array();
  for (int i = 0; i < 6; ++i) a.push_back(x[i]);
  return a;
}

// The run's identity, its outcome (sim::OutcomeFields()), its trajectory hash, then (with
// timings) the wall-clock fields and the update-time histogram. This order is results_sha256's.
json RecordJson(const record::RunRecord& r, bool with_timings) {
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
  internal::PutOutcome(j, r, kDeterministic);
  j["trajectory_sha256"] = r.trajectory_sha256;
  if (with_timings) {
    internal::PutOutcome(j, r, kWallClock);
    json h = json::array();
    for (const auto& [i, n] : r.update_time_histogram.bins()) h.push_back(json::array({i, n}));
    j["update_time_histogram"] = h;  // [bin, count]: LogHistogram's bins
  }
  return j;
}

// The checksum of a record file's content: SHA-256 of its JSON with keys sorted, without the
// checksum itself (independent of key order and number spelling).
std::string RecordChecksum(nlohmann::json j) {
  j.erase(kRecordChecksumKey);
  return digest::Sha256Hex(j.dump());
}

// The update-time histogram of a record (since results.h5; older records have none).
void ReadHistogram(const json& j, const std::string& path, record::RunRecord* r) {
  if (!j.contains("update_time_histogram")) return;
  constexpr long long kLongMax = std::numeric_limits<long>::max();
  const json& h = j["update_time_histogram"];
  if (!h.is_array()) throw InputError(path, "update_time_histogram", "expected an array");
  for (const json& b : h) {
    if (!b.is_array() || b.size() != 2 || !b[0].is_number_integer() || !b[1].is_number_integer() ||
        b[0].get<long long>() < 0 || b[0].get<long long>() >= LogHistogram::kBins ||
        b[1].get<long long>() < 0 || b[1].get<long long>() > kLongMax)
      throw InputError(path, "update_time_histogram",
                       fmt::format("expected [bin, count] pairs with 0 <= bin < {} and count "
                                   ">= 0, got {}",
                                   LogHistogram::kBins, b.dump()));
    r->update_time_histogram.SetBin(static_cast<int>(b[0].get<long long>()),
                                    static_cast<long>(b[1].get<long long>()));
  }
}

void CheckChecksum(const json& j,
                   const std::string& text,
                   const std::string& path,
                   bool require_checksum) {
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
}

}  // namespace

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

std::string RunRecordFileText(const record::RunRecord& r) {
  json j = RecordJson(r, true);
  j[kRecordChecksumKey] = RecordChecksum(nlohmann::json::parse(j.dump()));
  return j.dump(2) + "\n";
}

std::string DeterministicJson(const record::RunRecord& r) { return RecordJson(r, false).dump(); }

record::RunRecord ReadRunRecord(const std::string& path, bool require_checksum) {
  return ParseRunRecord(ReadTextFile(path), path, require_checksum);
}

record::RunRecord ParseRunRecord(const std::string& text,
                                 const std::string& path,
                                 bool require_checksum) {
  const json j = internal::ParseJsonObject(text, path);
  record::RunRecord r;
  // Every field is type- and range-checked before conversion: nlohmann's get<> of a float into
  // an integer is undefined behaviour (found by record_fuzzer).
  auto field = [&](const char* key) -> const json& {
    if (!j.contains(key)) throw InputError(path, key, "missing field");
    return j[key];
  };
  auto integer = [&](const char* key, long long lo, long long hi) {
    return internal::JsonInteger(field(key), path, key, lo, hi);
  };
  auto index = [&](const char* key) -> std::uint64_t {
    const json& v = field(key);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
      throw InputError(path, key, "expected a non-negative integer, got " + v.dump());
    return v.get<std::uint64_t>();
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
    for (std::size_t i = 0; i < 6; ++i) {
      if (!v[i].is_number()) throw InputError(path, key, "expected a number, got " + v[i].dump());
      x[static_cast<int>(i)] = v[i].get<double>();
    }
    return x;
  };
  constexpr long long kIntMax = std::numeric_limits<int>::max();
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
  internal::GetOutcome(j, path, kDeterministic, &r);
  r.trajectory_sha256 = text_field("trajectory_sha256");
  internal::GetOutcome(j, path, kWallClock, &r);
  ReadHistogram(j, path, &r);
  CheckChecksum(j, text, path, require_checksum);  // last: a field out of range is told first
  return r;
}

std::string ResultsSha256(const std::vector<record::RunRecord>& records,
                          const std::vector<std::string>& governors) {
  digest::Sha256 h;
  for (const auto& g : governors)
    for (const auto& r : records)
      if (r.governor == g) h.Update(DeterministicJson(r));
  return h.HexDigest();
}

std::vector<record::RunRecord> ReadAllRecords(const std::filesystem::path& dir,
                                              const std::vector<std::string>& governors) {
  std::vector<record::RunRecord> out;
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
