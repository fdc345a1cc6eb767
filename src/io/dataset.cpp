// SPDX-License-Identifier: MIT
#include "ltsg/io/dataset.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "io/hdf5_internal.hpp"
#include "ltsg/build_info.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/common/random.hpp"
#include "ltsg/digest/sha256.hpp"
#include "ltsg/governor/shift_governor.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/sim/dispersion.hpp"

namespace ltsg::io {
namespace {

using internal::Check;
using internal::CreateGroup;
using internal::H5Handle;
using internal::WriteArray;
using internal::WriteAttr;
using internal::WriteStringAttr;

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

constexpr char kPartMagic[8] = {'L', 'T', 'S', 'G', 'P', 'R', 'T', '1'};
constexpr char kRelabelledPartMagic[8] = {'L', 'T', 'S', 'G', 'P', 'R', 'T', '2'};
// Every part ends with the SHA-256 of what precedes it, in hex.
constexpr std::size_t kPartTrailerBytes = 64;
constexpr int kValuesPerSample = 14;  // t, chief (6), deputy (6), t_back (+ t_back_prev: 15)
// Split stream: a fixed run index far from any trajectory's, so the split never shares draws.
constexpr std::uint64_t kSplitStream = 0xffffffff00000001ULL;

fs::path PartsDir(const std::string& out) { return fs::path(out + ".parts"); }
fs::path PartPath(const std::string& out, std::uint64_t k) {
  return PartsDir(out) / fmt::format("traj_{:06d}.bin", k);
}

[[noreturn]] void Bad(const std::string& file, const std::string& field, const std::string& why) {
  throw InputError(file, field, why, ExitCode::kDataset);
}

// ---- part files: header, then samples x 14 doubles (15 relabelled), native byte order ----
std::string EncodePart(const TrajectorySamples& s) {
  const bool relabelled = !s.t_back_prev_s.empty();
  std::string out(relabelled ? kRelabelledPartMagic : kPartMagic, sizeof(kPartMagic));
  auto put = [&](const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); };
  const std::uint64_t n = s.time_s.size();
  const std::uint8_t ok = s.success ? 1 : 0;
  put(&s.index, 8);
  put(&n, 8);
  put(&ok, 1);
  put(s.initial_deputy_eci.data(), 48);
  for (std::size_t i = 0; i < n; ++i) {
    put(&s.time_s[i], 8);
    put(s.chief_eci[i].data(), 48);
    put(s.deputy_eci[i].data(), 48);
    put(&s.t_back_s[i], 8);
    if (relabelled) put(&s.t_back_prev_s[i], 8);
  }
  out += digest::Sha256Hex(out);  // the trailer: a damaged part is refused, never assembled
  return out;
}

}  // namespace

TrajectorySamples ParseDatasetPart(std::string b, const std::string& source, std::uint64_t index) {
  const fs::path p(source);
  if (b.size() < kPartTrailerBytes)
    Bad(p.string(), "", "not an ltsg trajectory part (shorter than its checksum)");
  const std::string trailer = b.substr(b.size() - kPartTrailerBytes);
  b.resize(b.size() - kPartTrailerBytes);
  if (digest::Sha256Hex(b) != trailer)
    Bad(p.string(), "sha256",
        "does not match the part's content: the part was damaged (or written by an ltsg before "
        "parts carried a checksum); delete it and rerun with --resume to fly it again");
  const std::size_t head = sizeof(kPartMagic) + 8 + 8 + 1 + 48;
  const bool relabelled = b.size() >= head && std::memcmp(b.data(), kRelabelledPartMagic,
                                                          sizeof(kRelabelledPartMagic)) == 0;
  if (b.size() < head ||
      (!relabelled && std::memcmp(b.data(), kPartMagic, sizeof(kPartMagic)) != 0))
    Bad(p.string(), "", "not an ltsg trajectory part (bad magic or truncated header)");
  const std::size_t values = kValuesPerSample + (relabelled ? 1 : 0);
  TrajectorySamples s;
  std::size_t at = sizeof(kPartMagic);
  auto get = [&](void* dst, std::size_t n) {
    std::memcpy(dst, b.data() + at, n);
    at += n;
  };
  std::uint64_t n = 0;
  std::uint8_t ok = 0;
  get(&s.index, 8);
  get(&n, 8);
  get(&ok, 1);
  get(s.initial_deputy_eci.data(), 48);
  if (n > (b.size() - head) / (values * 8) || b.size() != head + n * values * 8)
    Bad(p.string(), "", fmt::format("truncated: {} bytes for {} samples", b.size(), n));
  s.success = ok != 0;
  s.time_s.resize(n);
  s.chief_eci.resize(n);
  s.deputy_eci.resize(n);
  s.t_back_s.resize(n);
  if (relabelled) s.t_back_prev_s.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    get(&s.time_s[i], 8);
    get(s.chief_eci[i].data(), 48);
    get(s.deputy_eci[i].data(), 48);
    get(&s.t_back_s[i], 8);
    if (relabelled) get(&s.t_back_prev_s[i], 8);
  }
  if (s.index != index)
    Bad(p.string(), "index",
        fmt::format("holds trajectory {}, its name says {}: delete it and rerun with --resume",
                    s.index, index));
  return s;
}

namespace {

// Decodes part `p`, which must hold trajectory `index`, and checks its SHA-256 trailer.
TrajectorySamples DecodePart(const fs::path& p, std::uint64_t index) {
  return ParseDatasetPart(ReadTextFile(p), p.string(), index);
}

std::vector<double> Flatten(const std::vector<State>& v) {
  std::vector<double> out(v.size() * 6);
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 6; ++k) out[6 * i + static_cast<std::size_t>(k)] = v[i][k];
  return out;
}

std::string ContentHash(const Dataset& d) {
  std::string buf;
  auto add = [&](const void* p, std::size_t n) { buf.append(static_cast<const char*>(p), n); };
  const auto chief = Flatten(d.chief_eci), deputy = Flatten(d.deputy_eci),
             init = Flatten(d.initial_deputy_eci);
  add(d.trajectory_index.data(), d.trajectory_index.size() * 8);
  add(d.split.data(), d.split.size());
  add(d.success.data(), d.success.size());
  add(init.data(), init.size() * 8);
  add(d.offset.data(), d.offset.size() * 8);
  for (const auto* v : {&d.time_s, &d.t_back_s, &d.distance_km, &d.phase_s})
    add(v->data(), v->size() * 8);
  add(chief.data(), chief.size() * 8);
  add(deputy.data(), deputy.size() * 8);
  add(d.scenario_hash.data(), d.scenario_hash.size());
  if (d.relabel) {  // schema 2: the flown shifts and who flew them are part of the content
    add(d.t_back_prev_s.data(), d.t_back_prev_s.size() * 8);
    const RelabelProvenance& r = *d.relabel;
    const std::string who = fmt::format("relabel model={} sha256={} rule={} round={}", r.model_name,
                                        r.model_sha256, r.rule, r.round);
    add(who.data(), who.size());
  }
  return digest::Sha256Hex(buf);
}

std::vector<State> Unflatten(const std::vector<double>& v) {
  std::vector<State> out(v.size() / 6);
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int k = 0; k < 6; ++k) out[i][k] = v[6 * i + static_cast<std::size_t>(k)];
  return out;
}

json PartsManifest(const config::Scenario& sc,
                   std::uint64_t seed,
                   int trajectories,
                   const std::optional<RelabelProvenance>& relabel) {
  json m = json::parse(ProgramIdentityJson());
  m["kind"] = relabel ? "relabelled_dataset" : "dataset";
  m["scenario"] = sc.name;
  m["scenario_hash"] = sc.hash;
  m["seed"] = seed;
  m["trajectories"] = trajectories;
  m["p_tsg_s"] = sc.update_period_s;
  if (relabel)
    m["relabel"] = {{"model_name", relabel->model_name},
                    {"model_sha256", relabel->model_sha256},
                    {"rule", relabel->rule},
                    {"round", relabel->round}};
  return m;
}

std::optional<RelabelProvenance> RelabelOfManifest(const json& m) {
  if (!m.contains("relabel")) return std::nullopt;
  const json& r = m["relabel"];
  return RelabelProvenance{r.at("model_name").get<std::string>(),
                           r.at("model_sha256").get<std::string>(), r.at("rule").get<std::string>(),
                           r.at("round").get<int>()};
}

}  // namespace

std::vector<std::uint8_t> SplitTrajectories(std::size_t n, std::uint64_t seed) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  Random rng(seed, kSplitStream);
  for (std::size_t i = n; i > 1; --i) {  // Fisher-Yates with our own generator (portable)
    const std::size_t j = static_cast<std::size_t>(rng.NextU64() % i);
    std::swap(order[i - 1], order[j]);
  }
  const std::size_t n_train = (n * 6 + 5) / 10, n_val = (n * 2 + 5) / 10;
  std::vector<std::uint8_t> split(n);
  for (std::size_t r = 0; r < n; ++r) {
    split[order[r]] = static_cast<std::uint8_t>(r < n_train           ? Split::kTrain
                                                : r < n_train + n_val ? Split::kValidation
                                                                      : Split::kTest);
  }
  return split;
}

void WriteDataset(const Dataset& d, const std::string& path) {
  if (d.relabel.has_value() != (d.schema_version == kRelabelledSchemaVersion))
    throw std::invalid_argument("WriteDataset: a relabelled dataset is schema 2, and only it");
  if (d.relabel && d.t_back_prev_s.size() != d.samples())
    throw std::invalid_argument("WriteDataset: t_back_prev_s needs one value per sample");
  internal::QuietHdf5();
  const fs::path target(path);
  const fs::path tmp =
      target.parent_path() / fmt::format(".{}.tmp.{}", target.filename().string(), ::getpid());
  try {
    H5Handle file{H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
    if (file.id < 0) throw IoError(tmp.string() + ": cannot create HDF5 file");
    const int version = d.schema_version;
    WriteAttr(file.id, "schema_version", H5T_NATIVE_INT, &version);
    if (d.relabel) {
      WriteStringAttr(file.id, "relabel_model", d.relabel->model_name);
      WriteStringAttr(file.id, "relabel_model_sha256", d.relabel->model_sha256);
      WriteStringAttr(file.id, "relabel_rule", d.relabel->rule);
      WriteAttr(file.id, "relabel_round", H5T_NATIVE_INT, &d.relabel->round);
    }
    WriteStringAttr(file.id, "scenario", d.scenario_name);
    WriteStringAttr(file.id, "scenario_hash", d.scenario_hash);
    WriteAttr(file.id, "seed", H5T_NATIVE_UINT64, &d.seed);
    WriteAttr(file.id, "p_tsg_s", H5T_NATIVE_DOUBLE, &d.p_tsg_s);
    WriteAttr(file.id, "period_s", H5T_NATIVE_DOUBLE, &d.period_s);
    WriteStringAttr(file.id, "split", "trajectory-level 60/20/20 (0 train, 1 validation, 2 test)");
    WriteStringAttr(file.id, "content_sha256", d.content_sha256);
    WriteStringAttr(file.id, "program", fmt::format("ltsg {} ({})", kVersion, GitCommit()));
    const hsize_t m = d.trajectories(), n = d.samples();
    H5Handle tg{CreateGroup(file.id, "trajectories"), H5Gclose};
    WriteArray(tg.id, "index", H5T_NATIVE_UINT64, {m}, d.trajectory_index.data());
    WriteArray(tg.id, "split", H5T_NATIVE_UINT8, {m}, d.split.data());
    WriteArray(tg.id, "success", H5T_NATIVE_UINT8, {m}, d.success.data());
    const auto init = Flatten(d.initial_deputy_eci);
    WriteArray(tg.id, "initial_deputy_eci", H5T_NATIVE_DOUBLE, {m, 6}, init.data());
    WriteArray(tg.id, "offset", H5T_NATIVE_INT64, {m + 1}, d.offset.data());
    H5Handle sg{CreateGroup(file.id, "samples"), H5Gclose};
    WriteArray(sg.id, "time_s", H5T_NATIVE_DOUBLE, {n}, d.time_s.data());
    const auto chief = Flatten(d.chief_eci), deputy = Flatten(d.deputy_eci);
    WriteArray(sg.id, "chief_eci", H5T_NATIVE_DOUBLE, {n, 6}, chief.data());
    WriteArray(sg.id, "deputy_eci", H5T_NATIVE_DOUBLE, {n, 6}, deputy.data());
    WriteArray(sg.id, "t_back_s", H5T_NATIVE_DOUBLE, {n}, d.t_back_s.data());
    WriteArray(sg.id, "distance_km", H5T_NATIVE_DOUBLE, {n}, d.distance_km.data());
    WriteArray(sg.id, "phase_s", H5T_NATIVE_DOUBLE, {n}, d.phase_s.data());
    if (d.relabel)
      WriteArray(sg.id, "t_back_prev_s", H5T_NATIVE_DOUBLE, {n}, d.t_back_prev_s.data());
    Check(H5Fflush(file.id, H5F_SCOPE_GLOBAL), "flush");
    internal::CloseChecked(file, tmp.string());
    internal::FsyncChecked(tmp.string());
    // Read back before it replaces anything: HDF5 does not report every failed write (a full
    // disk), and a damaged file must never take the place of the inputs it was made from. (A
    // dataset that is inconsistent on purpose, as tests write, cannot be checked so.)
    const bool valid =
        d.content_sha256 == ContentHash(d) &&
        (d.schema_version == kDatasetSchemaVersion || d.schema_version == kRelabelledSchemaVersion);
    if (valid) ReadDataset(tmp.string());
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw IoError(fmt::format("{}: not written: {}{}", path, e.what(), DiskNote(target)));
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    fs::remove(tmp);
    throw IoError(path + ": rename failed: " + std::strerror(errno));
  }
}

std::string DatasetContentSha256(const Dataset& d) { return ContentHash(d); }

Dataset ReadDataset(const std::string& path) {
  internal::QuietHdf5();
  std::error_code ec;
  CheckExists(path, ExitCode::kDataset);
  if (fs::is_directory(path, ec)) Bad(path, "", "is a directory, expected an HDF5 file");
  CheckRegularFile(path, ExitCode::kDataset, std::numeric_limits<std::uintmax_t>::max());
  if (H5Fis_hdf5(path.c_str()) <= 0) Bad(path, "", "not an HDF5 file");
  H5Handle file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0) Bad(path, "", "cannot be opened as HDF5 (truncated or corrupt?)");
  const internal::H5Reader r(path, ExitCode::kDataset);
  Dataset d;
  d.path = path;
  // Read in 64 bits: HDF5 would clamp a larger stored value into an int.
  const std::int64_t version =
      r.NumberAttr<std::int64_t>(file.id, "schema_version", H5T_NATIVE_INT64, H5T_INTEGER);
  if (version != kDatasetSchemaVersion && version != kRelabelledSchemaVersion)
    Bad(path, "attribute schema_version",
        fmt::format("{} is not supported; this ltsg reads versions {} and {}", version,
                    kDatasetSchemaVersion, kRelabelledSchemaVersion));
  d.schema_version = static_cast<int>(version);
  if (d.schema_version == kRelabelledSchemaVersion) {
    RelabelProvenance rp;
    rp.model_name = r.StringAttr(file.id, "relabel_model");
    rp.model_sha256 = r.StringAttr(file.id, "relabel_model_sha256");
    rp.rule = r.StringAttr(file.id, "relabel_rule");
    const std::int64_t round =
        r.NumberAttr<std::int64_t>(file.id, "relabel_round", H5T_NATIVE_INT64, H5T_INTEGER);
    if (round < 1 || round > std::numeric_limits<int>::max())
      Bad(path, "attribute relabel_round",
          fmt::format("= {}: must be in [1, {}]", round, std::numeric_limits<int>::max()));
    rp.round = static_cast<int>(round);
    d.relabel = rp;
  }
  d.scenario_name = r.StringAttr(file.id, "scenario");
  d.scenario_hash = r.StringAttr(file.id, "scenario_hash");
  d.seed = r.NumberAttr<std::uint64_t>(file.id, "seed", H5T_NATIVE_UINT64, H5T_INTEGER);
  d.p_tsg_s = r.NumberAttr<double>(file.id, "p_tsg_s", H5T_NATIVE_DOUBLE, H5T_FLOAT);
  d.period_s = r.NumberAttr<double>(file.id, "period_s", H5T_NATIVE_DOUBLE, H5T_FLOAT);
  d.content_sha256 = r.StringAttr(file.id, "content_sha256");
  hsize_t m = 0, n = 0;
  d.trajectory_index = r.Array<std::uint64_t>(file.id, "/trajectories/index", H5T_NATIVE_UINT64,
                                              H5T_INTEGER, {0}, &m);
  if (m == 0) Bad(path, "/trajectories/index", "the dataset is empty (no trajectories)");
  d.split =
      r.Array<std::uint8_t>(file.id, "/trajectories/split", H5T_NATIVE_UINT8, H5T_INTEGER, {m});
  d.success =
      r.Array<std::uint8_t>(file.id, "/trajectories/success", H5T_NATIVE_UINT8, H5T_INTEGER, {m});
  d.initial_deputy_eci = Unflatten(r.Array<double>(file.id, "/trajectories/initial_deputy_eci",
                                                   H5T_NATIVE_DOUBLE, H5T_FLOAT, {m, 6}));
  d.offset = r.Array<std::int64_t>(file.id, "/trajectories/offset", H5T_NATIVE_INT64, H5T_INTEGER,
                                   {m + 1});
  d.time_s = r.Array<double>(file.id, "/samples/time_s", H5T_NATIVE_DOUBLE, H5T_FLOAT, {0}, &n);
  if (n == 0) Bad(path, "/samples/time_s", "the dataset is empty (no samples)");
  d.chief_eci = Unflatten(
      r.Array<double>(file.id, "/samples/chief_eci", H5T_NATIVE_DOUBLE, H5T_FLOAT, {n, 6}));
  d.deputy_eci = Unflatten(
      r.Array<double>(file.id, "/samples/deputy_eci", H5T_NATIVE_DOUBLE, H5T_FLOAT, {n, 6}));
  d.t_back_s = r.Array<double>(file.id, "/samples/t_back_s", H5T_NATIVE_DOUBLE, H5T_FLOAT, {n});
  d.distance_km =
      r.Array<double>(file.id, "/samples/distance_km", H5T_NATIVE_DOUBLE, H5T_FLOAT, {n});
  d.phase_s = r.Array<double>(file.id, "/samples/phase_s", H5T_NATIVE_DOUBLE, H5T_FLOAT, {n});
  if (d.relabel)
    d.t_back_prev_s =
        r.Array<double>(file.id, "/samples/t_back_prev_s", H5T_NATIVE_DOUBLE, H5T_FLOAT, {n});
  // Structure and values.
  if (d.offset.front() != 0 || d.offset.back() != static_cast<std::int64_t>(n))
    Bad(path, "/trajectories/offset", fmt::format("must run from 0 to {} (the sample count)", n));
  for (std::size_t t = 0; t < m; ++t) {
    if (d.offset[t + 1] < d.offset[t])
      Bad(path, "/trajectories/offset", fmt::format("decreases at {}", t));
    if (d.split[t] > 2)
      Bad(path, "/trajectories/split",
          fmt::format("value {} at {} (expected 0, 1, 2)", d.split[t], t));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(d.time_s[i]) || !d.chief_eci[i].allFinite() ||
        !d.deputy_eci[i].allFinite() || !std::isfinite(d.distance_km[i]) ||
        !std::isfinite(d.phase_s[i]))
      Bad(path, "/samples", fmt::format("row {} holds a NaN or infinite value", i));
    if (!(std::abs(d.t_back_s[i]) <= d.period_s))
      Bad(path, "/samples/t_back_s",
          fmt::format("row {}: label {} is more than one period ({} s) from 0", i, d.t_back_s[i],
                      d.period_s));
    if (d.relabel && !(std::abs(d.t_back_prev_s[i]) <= d.period_s))
      Bad(path, "/samples/t_back_prev_s",
          fmt::format("row {}: shift {} is not finite or more than one period ({} s) from 0", i,
                      d.t_back_prev_s[i], d.period_s));
  }
  // Every label lies on the approach side of 0 (SPEC §5): all <= 0 (-V-bar) or all >= 0.
  const auto neg =
      std::find_if(d.t_back_s.begin(), d.t_back_s.end(), [](double t) { return t < 0.0; });
  const auto pos =
      std::find_if(d.t_back_s.begin(), d.t_back_s.end(), [](double t) { return t > 0.0; });
  if (neg != d.t_back_s.end() && pos != d.t_back_s.end())
    Bad(path, "/samples/t_back_s",
        fmt::format("labels on both sides of 0 (row {}: {}, row {}: {}): a dataset has one "
                    "approach side",
                    neg - d.t_back_s.begin(), *neg, pos - d.t_back_s.begin(), *pos));
  if (ContentHash(d) != d.content_sha256)
    Bad(path, "attribute content_sha256",
        "does not match the data: the file was modified or corrupted");
  return d;
}

DatasetResult AssembleDataset(const std::string& path, bool keep_parts) {
  const fs::path parts = PartsDir(path);
  const json m = json::parse(ReadTextFile(parts / "manifest.json"));
  const int total = m["trajectories"].get<int>();
  DatasetResult res;
  res.path = path;
  res.parts_total = total;
  std::vector<TrajectorySamples> trajs;
  for (int k = 0; k < total; ++k) {
    const fs::path p = PartPath(path, static_cast<std::uint64_t>(k));
    if (!fs::exists(p)) continue;
    trajs.push_back(DecodePart(p, static_cast<std::uint64_t>(k)));
  }
  res.parts_present = static_cast<int>(trajs.size());
  if (res.parts_present < total) return res;  // other shards still running
  const fs::path lock = parts / "assemble.lock";
  const int fd = ::open(lock.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (fs::exists(path)) return res;  // another shard assembled it meanwhile
    throw InputError(lock.string(), "",
                     "another process is assembling this dataset, or a previous assembly died; "
                     "if no ltsg dataset is running, remove the lock and rerun with --resume",
                     ExitCode::kDataset);
  }
  const std::string owner = fmt::format("{}\n", ::getpid());
  if (::write(fd, owner.data(), owner.size()) < 0) { /* informational only */
  }
  ::close(fd);
  struct Unlock {  // releases the lock; then removes the parts directory if it is empty
    fs::path lock, dir;
    ~Unlock() {
      std::error_code ec;
      fs::remove(lock, ec);
      fs::remove(dir, ec);  // fails harmlessly when parts are kept
    }
  } unlock{lock, parts};
  for (const auto& e : fs::directory_iterator(parts)) {  // every writer is done: drop temporaries
    const std::string name = e.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp.") != std::string::npos)
      fs::remove(e.path());
  }
  const config::Scenario sc = config::ParseScenario(ReadTextFile(parts / "config.resolved.toml"),
                                                    (parts / "config.resolved.toml").string());
  Dataset d;
  d.scenario_name = sc.name;
  d.scenario_hash = sc.hash;
  d.seed = m["seed"].get<std::uint64_t>();
  d.relabel = RelabelOfManifest(m);
  d.schema_version = d.relabel ? kRelabelledSchemaVersion : kDatasetSchemaVersion;
  d.p_tsg_s = sc.update_period_s;
  const governor::ClosedLoopModel model(sc.chief, sc.closed_loop);
  d.period_s = model.period_s();
  d.split = SplitTrajectories(trajs.size(), d.seed);
  d.offset.push_back(0);
  for (const auto& t : trajs) {
    if (t.t_back_prev_s.empty() == d.relabel.has_value())
      Bad(PartPath(path, t.index).string(), "",
          d.relabel ? "a TSG part in a relabelled dataset's parts"
                    : "a relabelled part in a TSG dataset's parts");
    d.t_back_prev_s.insert(d.t_back_prev_s.end(), t.t_back_prev_s.begin(), t.t_back_prev_s.end());
    d.trajectory_index.push_back(t.index);
    d.success.push_back(t.success ? 1 : 0);
    d.initial_deputy_eci.push_back(t.initial_deputy_eci);
    for (std::size_t i = 0; i < t.time_s.size(); ++i) {
      d.time_s.push_back(t.time_s[i]);
      d.chief_eci.push_back(t.chief_eci[i]);
      d.deputy_eci.push_back(t.deputy_eci[i]);
      d.t_back_s.push_back(t.t_back_s[i]);
      d.distance_km.push_back((Position(t.deputy_eci[i]) - Position(t.chief_eci[i])).norm());
      d.phase_s.push_back(std::fmod(t.time_s[i], d.period_s));
    }
    d.offset.push_back(static_cast<std::int64_t>(d.time_s.size()));
  }
  d.content_sha256 = ContentHash(d);
  WriteDataset(d, path);
  if (!keep_parts) {
    for (const auto& t : trajs) fs::remove(PartPath(path, t.index));
    fs::remove(parts / "manifest.json");
    fs::remove(parts / "config.resolved.toml");
  }
  res.assembled = true;
  return res;
}

std::string DatasetPartPath(const std::string& out_path, std::uint64_t index) {
  return PartPath(out_path, index).string();
}

void WriteDatasetPart(const std::string& out_path, const TrajectorySamples& samples) {
  WriteFileAtomic(PartPath(out_path, samples.index).string(), EncodePart(samples));
}

void OpenDatasetParts(const config::Scenario& sc,
                      const std::string& out_path,
                      std::uint64_t seed,
                      int trajectories,
                      bool resume,
                      int shard_count,
                      const std::optional<RelabelProvenance>& relabel) {
  const fs::path parts = PartsDir(out_path);
  const json manifest = PartsManifest(sc, seed, trajectories, relabel);
  if (fs::exists(parts / "manifest.json")) {
    const json have = json::parse(ReadTextFile(parts / "manifest.json"));
    for (const char* key : {"scenario_hash", "seed", "trajectories", "relabel"})
      if (have.value(key, json()) != manifest.value(key, json()))
        throw InputError((parts / "manifest.json").string(), key,
                         "the parts belong to another dataset; remove them or use a new --out");
    if (!resume) {
      // Parts of an interrupted single-process run are reused only on request (shards share
      // the parts directory and find each other's parts there).
      bool any = false;
      for (const auto& e : fs::directory_iterator(parts))
        any = any || e.path().extension() == ".bin";
      if (any && shard_count == 1)
        throw InputError(parts.string(), "--resume",
                         "holds parts of an interrupted run; pass --resume");
    }
  }
  // Shards may share the parts directory: temporaries of a killed writer are harmless (readers
  // open exact part names) and are removed at assembly, under the lock, never here.
  fs::create_directories(parts);
  WriteFileAtomic((parts / "manifest.json").string(), manifest.dump(2) + "\n");
  WriteFileAtomic((parts / "config.resolved.toml").string(), sc.resolved_toml);
}

}  // namespace ltsg::io
