// SPDX-License-Identifier: MIT
#include "ltsg/io/results_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <utility>

#include "io/hdf5_internal.hpp"
#include "io/outcome_io.hpp"
#include "ltsg/astro/frames.hpp"
#include "ltsg/build_info.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/digest/sha256.hpp"
#include "ltsg/io/files.hpp"

namespace ltsg::io {
namespace {

namespace fs = std::filesystem;
using internal::Check;
using internal::CreateGroup;
using internal::H5Handle;
using internal::WriteAttr;
using internal::WriteStringAttr;

constexpr int kResultsSchemaVersion = 1;
constexpr char kFormat[] = "ltsg-results";
constexpr char kStagedMagic[8] = {'L', 'T', 'S', 'G', 'T', 'R', 'J', '1'};
constexpr hsize_t kChunkRows = 4096;

// ---- the runs table: one descriptor per compound member ----

enum class Kind { kU64, kI64, kI32, kU8, kF64, kStr };

struct Member {
  std::string name;
  Kind kind;
  std::string units;
  bool required;
  std::function<void(const record::RunRecord&, void*)> put;  // record -> member bytes
  std::function<void(record::RunRecord&, const void*)> get;  // member bytes -> record
};

std::size_t SizeOf(Kind k) {
  switch (k) {
    case Kind::kU64:
    case Kind::kI64:
    case Kind::kF64:
      return 8;
    case Kind::kI32:
      return 4;
    case Kind::kU8:
      return 1;
    case Kind::kStr:
      return sizeof(char*);
  }
  return 8;
}

hid_t StringType() {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

hid_t NativeType(Kind k) {
  switch (k) {
    case Kind::kU64:
      return H5T_NATIVE_UINT64;
    case Kind::kI64:
      return H5T_NATIVE_INT64;
    case Kind::kI32:
      return H5T_NATIVE_INT32;
    case Kind::kU8:
      return H5T_NATIVE_UINT8;
    case Kind::kF64:
      return H5T_NATIVE_DOUBLE;
    case Kind::kStr:
      break;
  }
  return H5T_NATIVE_DOUBLE;
}

template <typename T>
void Put(void* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}
template <typename T>
T Get(const void* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

double OptValue(const std::optional<double>& v) {
  return v ? *v : std::numeric_limits<double>::quiet_NaN();
}
std::optional<double> OptOf(double v) {
  return std::isnan(v) ? std::nullopt : std::optional<double>(v);
}

// Strings are written from pointers into the record (valid while the record lives) and read
// into std::string before the file's buffers are reclaimed.
Member Str(const char* name, std::string record::RunRecord::*m) {
  return {name,
          Kind::kStr,
          "",
          true,
          [m](const record::RunRecord& r, void* p) { Put<const char*>(p, (r.*m).c_str()); },
          [m](record::RunRecord& r, const void* p) {
            const char* s = Get<const char*>(p);
            r.*m = s != nullptr ? s : "";
          }};
}
// An integer member stored as `Stored` (int32, uint64) in the file.
template <typename Stored, typename T>
Member Integer(const char* name, Kind kind, T record::RunRecord::*m) {
  return {name,
          kind,
          "",
          true,
          [m](const record::RunRecord& r, void* p) { Put<Stored>(p, static_cast<Stored>(r.*m)); },
          [m](record::RunRecord& r, const void* p) { r.*m = static_cast<T>(Get<Stored>(p)); }};
}
Member StateMember(const std::string& name, const char* units, State record::RunRecord::*m, int i) {
  return {name,
          Kind::kF64,
          units,
          true,
          [m, i](const record::RunRecord& r, void* p) { Put<double>(p, (r.*m)[i]); },
          [m, i](record::RunRecord& r, const void* p) { (r.*m)[i] = Get<double>(p); }};
}

// The /runs member of one outcome field (sim::OutcomeFields()): reals and optional reals (NaN
// when absent) as float64, counters as int64, flags as uint8, text and the status as strings.
// Required: the fields of the first version, counters excepted (InFirstVersion).
Member OutcomeMember(const sim::OutcomeField& f) {
  const std::string name(f.name);
  const std::string units(f.unit);
  const bool required = internal::InFirstVersion(f) && f.counter == nullptr;
  return std::visit(
      [&](auto m) -> Member {
        using T = std::remove_cvref_t<decltype(std::declval<record::RunRecord&>().*m)>;
        if constexpr (std::is_same_v<T, double>) {
          return {name,
                  Kind::kF64,
                  units,
                  required,
                  [m](const record::RunRecord& r, void* p) { Put<double>(p, r.*m); },
                  [m](record::RunRecord& r, const void* p) { r.*m = Get<double>(p); }};
        } else if constexpr (std::is_same_v<T, std::optional<double>>) {
          return {name,
                  Kind::kF64,
                  units,
                  required,
                  [m](const record::RunRecord& r, void* p) { Put<double>(p, OptValue(r.*m)); },
                  [m](record::RunRecord& r, const void* p) { r.*m = OptOf(Get<double>(p)); }};
        } else if constexpr (std::is_same_v<T, long>) {
          return {name,
                  Kind::kI64,
                  "",
                  required,
                  [m](const record::RunRecord& r, void* p) { Put<std::int64_t>(p, r.*m); },
                  [m](record::RunRecord& r, const void* p) { r.*m = Get<std::int64_t>(p); }};
        } else if constexpr (std::is_same_v<T, bool>) {
          return {name,
                  Kind::kU8,
                  "",
                  required,
                  [m](const record::RunRecord& r, void* p) { Put<std::uint8_t>(p, r.*m ? 1 : 0); },
                  [m](record::RunRecord& r, const void* p) { r.*m = Get<std::uint8_t>(p) != 0; }};
        } else if constexpr (std::is_same_v<T, std::string>) {
          return {name,
                  Kind::kStr,
                  "",
                  required,
                  [m](const record::RunRecord& r, void* p) { Put<const char*>(p, (r.*m).c_str()); },
                  [m](record::RunRecord& r, const void* p) {
                    const char* c = Get<const char*>(p);
                    r.*m = c != nullptr ? c : "";
                  }};
        } else {
          static_assert(std::is_same_v<T, sim::MissionStatus>);
          return {name,
                  Kind::kStr,
                  "",
                  required,
                  [m](const record::RunRecord& r, void* p) {
                    Put<const char*>(p, sim::ToString(r.*m));
                  },
                  [m](record::RunRecord& r, const void* p) {
                    const char* c = Get<const char*>(p);
                    const std::optional<sim::MissionStatus> st =
                        sim::ParseMissionStatus(c != nullptr ? c : "");
                    if (!st) throw std::invalid_argument(c != nullptr ? c : "");
                    r.*m = *st;
                  }};
        }
      },
      f.member);
}

// Every member of /runs, in file order: the run's identity, its outcome (sim::OutcomeFields()),
// its trajectory hash, the wall-clock outcome fields. A new outcome field lands here without a
// line of this file.
const std::vector<Member>& Members() {
  static const std::vector<Member> members = [] {
    std::vector<Member> m;
    m.push_back(Integer<std::uint64_t>("run_index", Kind::kU64, &record::RunRecord::run_index));
    m.push_back(Integer<std::uint64_t>("seed", Kind::kU64, &record::RunRecord::seed));
    m.push_back(Str("governor", &record::RunRecord::governor));
    m.push_back(Str("scenario_hash", &record::RunRecord::scenario_hash));
    m.push_back(Integer<std::int32_t>("draws", Kind::kI32, &record::RunRecord::draws));
    m.push_back(Integer<std::int32_t>("rejected", Kind::kI32, &record::RunRecord::rejected));
    const char* axes[] = {"x", "y", "z", "vx", "vy", "vz"};
    for (int i = 0; i < 6; ++i) {
      const char* u = i < 3 ? "km" : "km/s";
      const std::string suffix = i < 3 ? "_km" : "_km_s";
      m.push_back(StateMember(std::string("rel_") + axes[i] + suffix, u,
                              &record::RunRecord::relative_eci, i));
    }
    for (int i = 0; i < 6; ++i) {
      const char* u = i < 3 ? "km" : "km/s";
      const std::string suffix = i < 3 ? "_km" : "_km_s";
      m.push_back(StateMember(std::string("deputy_") + axes[i] + suffix, u,
                              &record::RunRecord::deputy_eci, i));
    }
    for (const sim::OutcomeField& f : sim::OutcomeFields())
      if (internal::Selected(f, {sim::kInRecord, false})) m.push_back(OutcomeMember(f));
    m.push_back(Str("trajectory_sha256", &record::RunRecord::trajectory_sha256));
    for (const sim::OutcomeField& f : sim::OutcomeFields())
      if (internal::Selected(f, {sim::kInRecord, true})) m.push_back(OutcomeMember(f));
    return m;
  }();
  return members;
}

// The trajectory offsets live in the runs table too, after the record's members.
constexpr char kOffsetMember[] = "trajectory_offset";
constexpr char kRowsMember[] = "trajectory_rows";

struct Layout {
  std::vector<std::size_t> offset;  // of each member in a row buffer
  std::size_t offset_at = 0, rows_at = 0, size = 0;
  std::vector<bool> present;  // members present (reading an older file)
};

// A compound type over the members marked present; the caller closes it.
hid_t CompoundType(const Layout& l) {
  const hid_t t = H5Tcreate(H5T_COMPOUND, l.size);
  const auto& ms = Members();
  for (std::size_t i = 0; i < ms.size(); ++i) {
    if (!l.present[i]) continue;
    if (ms[i].kind == Kind::kStr) {
      H5Handle s{StringType(), H5Tclose};
      H5Tinsert(t, ms[i].name.c_str(), l.offset[i], s.id);
    } else {
      H5Tinsert(t, ms[i].name.c_str(), l.offset[i], NativeType(ms[i].kind));
    }
  }
  H5Tinsert(t, kOffsetMember, l.offset_at, H5T_NATIVE_INT64);
  H5Tinsert(t, kRowsMember, l.rows_at, H5T_NATIVE_INT64);
  return t;
}

Layout MakeLayout(std::vector<bool> present) {
  Layout l;
  l.present = std::move(present);
  for (const Member& m : Members()) {
    const std::size_t a = SizeOf(m.kind);
    l.size = (l.size + a - 1) / a * a;
    l.offset.push_back(l.size);
    l.size += a;
  }
  l.size = (l.size + 7) / 8 * 8;
  l.offset_at = l.size;
  l.rows_at = l.size + 8;
  l.size += 16;
  return l;
}

// ---- trajectory arrays ----

// The attributes of the runs table.
constexpr const char* kRunsFrame =
    "rel_* : Deputy minus Chief at t0, ECI; deputy_* : Deputy at t0, ECI";
constexpr const char* kRunsMissing = "NaN: max_h*, dock_time_s when the mission has none";
std::string RunsUnits() {
  std::string units;
  for (const Member& m : Members())
    if (!m.units.empty()) units += (units.empty() ? "" : "; ") + m.name + " " + m.units;
  return units;
}
// The entries of a units attribute, sorted: files of an older member order read the same.
std::vector<std::string> UnitEntries(const std::string& units) {
  std::vector<std::string> e;
  for (std::size_t a = 0; a <= units.size();) {
    const std::size_t b = std::min(units.find("; ", a), units.size());
    e.push_back(units.substr(a, b - a));
    a = b + 2;
  }
  std::sort(e.begin(), e.end());
  return e;
}

void SetDatasetAttrs(hid_t ds, const record::TrajectoryColumn& c) {
  WriteStringAttr(ds, "units", c.units);
  WriteStringAttr(ds, "frame", c.frame);
  WriteStringAttr(ds, "description", c.description);
}

[[noreturn]] void Bad(const fs::path& file, const std::string& field, const std::string& why) {
  throw InputError(file.string(), field, why, ExitCode::kDataset);
}

std::string JoinNames(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

}  // namespace

record::TrajectoryTable CheckedTrajectory(record::TrajectoryTable t,
                                          const record::RunRecord& r,
                                          const std::string& source) {
  if (record::TrajectorySha256(t) != r.trajectory_sha256)
    Bad(source, fmt::format("run {} ({}) trajectory_sha256", r.run_index, r.governor),
        "differs from the run's record: the trajectory was damaged, truncated or belongs to "
        "another run; delete it and its record, then --resume");
  return t;
}

// ---- staged trajectories ----

fs::path StagedTrajectoryPath(const fs::path& dir, const std::string& gov, std::uint64_t k) {
  return dir / "runs" / gov / fmt::format("run_{:06d}.trajectory.bin", k);
}

void WriteStagedTrajectory(const fs::path& path, const record::TrajectoryTable& table) {
  std::string bytes(kStagedMagic, sizeof kStagedMagic);
  const std::uint64_t rows = table.rows();
  bytes.append(reinterpret_cast<const char*>(&rows), sizeof rows);
  bytes.append(reinterpret_cast<const char*>(table.values.data()),
               table.values.size() * sizeof(double));
  WriteFileAtomic(path.string(), bytes);
}

record::TrajectoryTable ReadStagedTrajectory(const fs::path& path) {
  const std::string bytes = ReadTextFile(path.string());
  constexpr std::size_t kHeader = sizeof kStagedMagic + sizeof(std::uint64_t);
  if (bytes.size() < kHeader || std::memcmp(bytes.data(), kStagedMagic, sizeof kStagedMagic) != 0)
    throw InputError(path.string(), "", "not a staged ltsg trajectory (bad header)");
  std::uint64_t rows = 0;
  std::memcpy(&rows, bytes.data() + sizeof kStagedMagic, sizeof rows);
  constexpr std::size_t kRowBytes = record::kTrajectoryColumns * sizeof(double);
  const std::size_t values = bytes.size() - kHeader;
  if (rows > values / kRowBytes || rows * kRowBytes != values)
    throw InputError(
        path.string(), "",
        fmt::format("declares {} rows but holds {} bytes of values: truncated", rows, values));
  record::TrajectoryTable t;
  t.values.resize(rows * record::kTrajectoryColumns);
  std::memcpy(t.values.data(), bytes.data() + kHeader, values);
  return t;
}

// ---- writer ----

struct ResultsWriter::Impl {
  fs::path path, tmp;
  ResultsInfo info;
  hid_t file = -1;
  std::vector<hid_t>
      datasets;  // one per record::TrajectoryColumns() entry, closed in the destructor
  hsize_t rows = 0;
  std::vector<record::RunRecord> records;
  std::vector<std::int64_t> offsets, counts;
  bool committed = false;

  ~Impl() {
    for (hid_t d : datasets) H5Dclose(d);
    datasets.clear();
    if (file >= 0) H5Fclose(file);
    if (!committed) {
      std::error_code ec;
      fs::remove(tmp, ec);
    }
  }
};

ResultsWriter::ResultsWriter(const fs::path& path, const ResultsInfo& info)
    : impl_(std::make_unique<Impl>()) {
  internal::QuietHdf5();
  Impl& w = *impl_;
  w.path = path;
  w.info = info;
  w.tmp = path.parent_path() / fmt::format(".{}.tmp.{}", path.filename().string(), ::getpid());
  w.file = H5Fcreate(w.tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (w.file < 0)
    throw IoError(w.tmp.string() + ": cannot create HDF5 file" + DiskNote(w.tmp.string()));
  const hid_t f = w.file;
  const int version = kResultsSchemaVersion;
  WriteStringAttr(f, "format", kFormat);
  WriteAttr(f, "schema_version", H5T_NATIVE_INT, &version);
  WriteStringAttr(f, "kind", info.kind);
  WriteStringAttr(f, "scenario", info.scenario);
  WriteStringAttr(f, "scenario_hash", info.scenario_hash);
  WriteAttr(f, "seed", H5T_NATIVE_UINT64, &info.seed);
  WriteAttr(f, "runs", H5T_NATIVE_INT, &info.runs);
  WriteStringAttr(f, "governors", JoinNames(info.governors));
  WriteStringAttr(f, "retain", info.retain);
  WriteAttr(f, "mu_km3_s2", H5T_NATIVE_DOUBLE, &info.mu_km3_s2);
  if (!info.epoch.empty()) WriteStringAttr(f, "epoch", info.epoch);
  WriteStringAttr(f, "program", fmt::format("ltsg {} ({})", kVersion, GitCommit()));
  WriteStringAttr(f, "layout",
                  "runs: one row per (run, governor); trajectories/<array>: rows "
                  "trajectory_offset .. trajectory_offset + trajectory_rows - 1 of that run "
                  "(offset -1: not kept); docs/results.md");
  H5Handle tg{CreateGroup(f, "trajectories"), H5Gclose};
  const bool deflate = H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0;
  for (const record::TrajectoryColumn& c : record::TrajectoryColumns()) {
    const int rank = c.width == 1 ? 1 : 2;
    const hsize_t dims[2] = {0, static_cast<hsize_t>(c.width)};
    const hsize_t maxdims[2] = {H5S_UNLIMITED, static_cast<hsize_t>(c.width)};
    const hsize_t chunk[2] = {kChunkRows, static_cast<hsize_t>(c.width)};
    H5Handle space{H5Screate_simple(rank, dims, maxdims), H5Sclose};
    H5Handle dcpl{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
    Check(H5Pset_obj_track_times(dcpl.id, false), "track times");
    Check(H5Pset_chunk(dcpl.id, rank, chunk), "chunk");
    if (deflate) {
      Check(H5Pset_shuffle(dcpl.id), "shuffle");
      Check(H5Pset_deflate(dcpl.id, 1), "deflate");
    }
    const hid_t ds =
        H5Dcreate2(tg.id, c.name, H5T_NATIVE_DOUBLE, space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT);
    if (ds < 0) throw IoError(std::string("HDF5: cannot create dataset ") + c.name);
    w.datasets.push_back(ds);
    SetDatasetAttrs(ds, c);
  }
}

ResultsWriter::~ResultsWriter() = default;

void ResultsWriter::Add(const record::RunRecord& record,
                        const record::TrajectoryTable* trajectory) {
  try {
    AddUnnamed(record, trajectory);
  } catch (const IoError& e) {
    throw IoError(
        fmt::format("{}: {}{}", impl_->path.string(), e.what(), DiskNote(impl_->path.string())));
  }
}

void ResultsWriter::AddUnnamed(const record::RunRecord& record,
                               const record::TrajectoryTable* trajectory) {
  Impl& w = *impl_;
  w.records.push_back(record);
  if (trajectory == nullptr) {
    w.offsets.push_back(-1);
    w.counts.push_back(0);
    return;
  }
  const hsize_t n = trajectory->rows();
  w.offsets.push_back(static_cast<std::int64_t>(w.rows));
  w.counts.push_back(static_cast<std::int64_t>(n));
  if (n == 0) return;
  std::vector<double> buf;
  const auto& cols = record::TrajectoryColumns();
  for (std::size_t c = 0; c < cols.size(); ++c) {
    const record::TrajectoryColumn& col = cols[c];
    buf.resize(n * static_cast<std::size_t>(col.width));
    for (hsize_t i = 0; i < n; ++i) {
      const double* row = trajectory->row(i);
      double* out = buf.data() + i * static_cast<std::size_t>(col.width);
      if (col.first >= 0) {
        std::copy(row + col.first, row + col.first + col.width, out);
      } else {
        const State rel = record::RelativeVnbOfRow(row, w.info.mu_km3_s2);
        for (int k = 0; k < 3; ++k) out[k] = record::Canonical(rel[(col.first == -1 ? 0 : 3) + k]);
      }
    }
    const int rank = col.width == 1 ? 1 : 2;
    const hsize_t new_dims[2] = {w.rows + n, static_cast<hsize_t>(col.width)};
    Check(H5Dset_extent(w.datasets[c], new_dims), col.name);
    H5Handle fspace{H5Dget_space(w.datasets[c]), H5Sclose};
    const hsize_t start[2] = {w.rows, 0};
    const hsize_t count[2] = {n, static_cast<hsize_t>(col.width)};
    Check(H5Sselect_hyperslab(fspace.id, H5S_SELECT_SET, start, nullptr, count, nullptr), col.name);
    H5Handle mspace{H5Screate_simple(rank, count, nullptr), H5Sclose};
    Check(H5Dwrite(w.datasets[c], H5T_NATIVE_DOUBLE, mspace.id, fspace.id, H5P_DEFAULT, buf.data()),
          col.name);
  }
  w.rows += n;
}

void ResultsWriter::Commit() {
  try {
    CommitUnnamed();
  } catch (const IoError& e) {
    throw IoError(
        fmt::format("{}: {}{}", impl_->path.string(), e.what(), DiskNote(impl_->path.string())));
  }
}

void ResultsWriter::CommitUnnamed() {
  Impl& w = *impl_;
  const hid_t f = w.file;
  const Layout l = MakeLayout(std::vector<bool>(Members().size(), true));
  H5Handle type{CompoundType(l), H5Tclose};
  std::vector<unsigned char> rows(l.size * w.records.size());
  const auto& ms = Members();
  for (std::size_t r = 0; r < w.records.size(); ++r) {
    unsigned char* row = rows.data() + r * l.size;
    for (std::size_t i = 0; i < ms.size(); ++i) ms[i].put(w.records[r], row + l.offset[i]);
    Put<std::int64_t>(row + l.offset_at, w.offsets[r]);
    Put<std::int64_t>(row + l.rows_at, w.counts[r]);
  }
  const hsize_t n = w.records.size();
  H5Handle space{H5Screate_simple(1, &n, nullptr), H5Sclose};
  H5Handle dcpl{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
  Check(H5Pset_obj_track_times(dcpl.id, false), "track times");
  H5Handle ds{H5Dcreate2(f, "runs", type.id, space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT),
              H5Dclose};
  if (ds.id < 0) throw IoError("HDF5: cannot create dataset runs");
  if (n > 0) Check(H5Dwrite(ds.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()), "runs");
  WriteStringAttr(f, "results_sha256", ResultsSha256(w.records, w.info.governors));
  WriteStringAttr(ds.id, "units", RunsUnits());
  WriteStringAttr(ds.id, "frame", kRunsFrame);
  WriteStringAttr(ds.id, "missing", kRunsMissing);
  for (hid_t d : w.datasets) H5Dclose(d);
  w.datasets.clear();
  Check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush");
  const herr_t closed = H5Fclose(f);
  w.file = -1;
  Check(closed, "close");
  internal::FsyncChecked(w.tmp.string());
  if (std::rename(w.tmp.c_str(), w.path.c_str()) != 0)
    throw IoError(w.path.string() + ": rename failed: " + std::strerror(errno));
  w.committed = true;
}

// ---- reader ----

struct ResultsFile::Impl {
  fs::path path;
  hid_t file = -1;
  ResultsInfo info;
  std::vector<ResultsRun> runs;
  std::map<std::pair<std::string, std::uint64_t>, std::size_t> index;
  hsize_t total_rows = 0;
  ~Impl() {
    if (file >= 0) H5Fclose(file);
  }
  // The root attributes: an ltsg results file of a schema this ltsg reads.
  void ReadInfo(const internal::H5Reader& rd);
  // The runs table: every required member present, rows read through Members().
  void ReadRuns();
  // The runs table is what ltsg wrote: its attributes, and its rows hash to results_sha256.
  void CheckRunsBound(const internal::H5Reader& rd) const;
  // Trajectory arrays: shapes and attributes agree, offsets stay inside.
  void CheckTrajectoryArrays(const internal::H5Reader& rd);
};

void ResultsFile::Impl::ReadInfo(const internal::H5Reader& rd) {
  const hid_t f = file;
  ResultsInfo& i = info;
  if (!rd.HasAttr(f, "format") || rd.StringAttr(f, "format") != kFormat)
    Bad(path, "attribute format", "missing or not \"ltsg-results\": not an ltsg results file");
  const std::int64_t version =
      rd.NumberAttr<std::int64_t>(f, "schema_version", H5T_NATIVE_INT64, H5T_INTEGER);
  if (version < 1 || version > kResultsSchemaVersion)
    Bad(path, "attribute schema_version",
        fmt::format("unsupported version {} (this ltsg reads 1 .. {})", version,
                    kResultsSchemaVersion));
  i.kind = rd.StringAttr(f, "kind");
  i.scenario = rd.StringAttr(f, "scenario");
  i.scenario_hash = rd.StringAttr(f, "scenario_hash");
  i.seed = rd.NumberAttr<std::uint64_t>(f, "seed", H5T_NATIVE_UINT64, H5T_INTEGER);
  i.runs = rd.NumberAttr<int>(f, "runs", H5T_NATIVE_INT, H5T_INTEGER);
  const std::string govs = rd.StringAttr(f, "governors");
  for (std::size_t a = 0; a <= govs.size();) {
    const std::size_t b = std::min(govs.find(',', a), govs.size());
    if (b > a) i.governors.push_back(govs.substr(a, b - a));
    a = b + 1;
  }
  i.retain = rd.StringAttr(f, "retain");
  i.mu_km3_s2 = rd.NumberAttr<double>(f, "mu_km3_s2", H5T_NATIVE_DOUBLE, H5T_FLOAT);
  i.results_sha256 = rd.StringAttr(f, "results_sha256");
  if (rd.HasAttr(f, "epoch")) i.epoch = rd.StringAttr(f, "epoch");
}

void ResultsFile::Impl::ReadRuns() {
  const hid_t f = file;
  Impl& r = *this;
  if (H5Lexists(f, "runs", H5P_DEFAULT) <= 0) Bad(path, "runs", "missing dataset");
  H5Handle ds{H5Dopen2(f, "runs", H5P_DEFAULT), H5Dclose};
  H5Handle ftype{H5Dget_type(ds.id), H5Tclose};
  if (H5Tget_class(ftype.id) != H5T_COMPOUND) Bad(path, "runs", "not a compound table");
  const auto& ms = Members();
  std::vector<bool> present(ms.size());
  for (std::size_t i = 0; i < ms.size(); ++i) {
    present[i] = H5Tget_member_index(ftype.id, ms[i].name.c_str()) >= 0;
    if (!present[i] && ms[i].required) Bad(path, "runs." + ms[i].name, "missing member");
  }
  for (const char* m : {kOffsetMember, kRowsMember})
    if (H5Tget_member_index(ftype.id, m) < 0) Bad(path, std::string("runs.") + m, "missing member");
  H5Handle space{H5Dget_space(ds.id), H5Sclose};
  if (H5Sget_simple_extent_ndims(space.id) != 1) Bad(path, "runs", "expected a 1-D table");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.id, &n, nullptr);
  const double stored = static_cast<double>(H5Dget_storage_size(ds.id));
  if (static_cast<double>(n) * static_cast<double>(H5Tget_size(ftype.id)) > stored + 1.0)
    Bad(path, "runs",
        fmt::format("declares {} rows but stores {:.3g} bytes: truncated", n, stored));
  const Layout l = MakeLayout(present);
  H5Handle mtype{CompoundType(l), H5Tclose};
  std::vector<unsigned char> buf(l.size * n);
  if (n > 0) {
    if (H5Dread(ds.id, mtype.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
      Bad(path, "runs", "cannot read the table (member types do not convert)");
  }
  r.runs.resize(n);
  for (hsize_t k = 0; k < n; ++k) {
    const unsigned char* row = buf.data() + k * l.size;
    ResultsRun& run = r.runs[k];
    for (std::size_t i = 0; i < ms.size(); ++i) {
      if (!present[i]) continue;
      try {
        ms[i].get(run.record, row + l.offset[i]);
      } catch (const std::invalid_argument& e) {
        H5Dvlen_reclaim(mtype.id, space.id, H5P_DEFAULT, buf.data());
        Bad(path, fmt::format("runs[{}].{}", k, ms[i].name),
            fmt::format("unknown value \"{}\"", e.what()));
      }
    }
    run.offset = Get<std::int64_t>(row + l.offset_at);
    run.rows = Get<std::int64_t>(row + l.rows_at);
    r.index[{run.record.governor, run.record.run_index}] = k;
  }
  if (n > 0) H5Dvlen_reclaim(mtype.id, space.id, H5P_DEFAULT, buf.data());
}

void ResultsFile::Impl::CheckRunsBound(const internal::H5Reader& rd) const {
  const Impl& r = *this;
  H5Handle ds{H5Dopen2(file, "runs", H5P_DEFAULT), H5Dclose};
  // The runs table and its attributes are bound: the attributes are what ltsg writes, the rows
  // hash to results_sha256 (run_record.hpp, ResultsSha256).
  for (const auto& [a, want] : {std::pair<const char*, std::string>{"units", RunsUnits()},
                                {"frame", kRunsFrame},
                                {"missing", kRunsMissing}}) {
    if (!rd.HasAttr(ds.id, a)) Bad(path, std::string("runs attribute ") + a, "missing");
    const std::string have = rd.StringAttr(ds.id, a);
    const bool same =
        std::string_view(a) == "units" ? UnitEntries(have) == UnitEntries(want) : have == want;
    if (!same)
      Bad(path, std::string("runs attribute ") + a,
          fmt::format("is \"{}\", ltsg writes \"{}\": the file was edited", rd.StringAttr(ds.id, a),
                      want));
  }
  {
    std::vector<record::RunRecord> records;
    records.reserve(r.runs.size());
    for (const ResultsRun& run : r.runs) records.push_back(run.record);
    const std::string h = ResultsSha256(records, r.info.governors);
    if (h != r.info.results_sha256)
      Bad(path, "runs",
          r.info.results_sha256.empty()
              ? std::string("no results_sha256 to check the table against: written by an ltsg "
                            "before the runs table was bound; fly it again")
              : fmt::format("hashes to {}, the attribute results_sha256 says {}: the table was "
                            "edited or damaged",
                            h.substr(0, 12), r.info.results_sha256.substr(0, 12)));
  }
}

void ResultsFile::Impl::CheckTrajectoryArrays(const internal::H5Reader& rd) {
  const hid_t f = file;
  // Trajectory arrays: shapes agree, offsets stay inside.
  hsize_t rows = 0;
  bool first = true;
  for (const record::TrajectoryColumn& c : record::TrajectoryColumns()) {
    const std::string name = std::string("trajectories/") + c.name;
    if (H5Lexists(f, "trajectories", H5P_DEFAULT) <= 0 ||
        H5Lexists(f, name.c_str(), H5P_DEFAULT) <= 0)
      Bad(path, name, "missing dataset");
    H5Handle d{H5Dopen2(f, name.c_str(), H5P_DEFAULT), H5Dclose};
    H5Handle t{H5Dget_type(d.id), H5Tclose};
    if (H5Tget_class(t.id) != H5T_FLOAT || H5Tget_size(t.id) != 8)
      Bad(path, name, "expected 8-byte floats");
    H5Handle sp{H5Dget_space(d.id), H5Sclose};
    const int rank = H5Sget_simple_extent_ndims(sp.id);
    hsize_t dims[2] = {0, 1};
    if (rank != (c.width == 1 ? 1 : 2)) Bad(path, name, fmt::format("rank {}", rank));
    H5Sget_simple_extent_dims(sp.id, dims, nullptr);
    if (rank == 2 && dims[1] != static_cast<hsize_t>(c.width))
      Bad(path, name, fmt::format("expected {} columns, got {}", c.width, dims[1]));
    if (!first && dims[0] != rows)
      Bad(path, name, fmt::format("{} rows, t_s has {}", dims[0], rows));
    rows = dims[0];
    first = false;
    for (const auto& [a, want] :
         {std::pair<const char*, std::string>{"units", c.units}, {"frame", c.frame}}) {
      if (!rd.HasAttr(d.id, a)) Bad(path, name, std::string("attribute ") + a + " missing");
      const std::string have = rd.StringAttr(d.id, a);
      if (have != want)
        Bad(path, name + " attribute " + a,
            fmt::format("is \"{}\", ltsg writes \"{}\": the file was edited", have, want));
    }
  }
  total_rows = rows;
  for (const ResultsRun& run : runs) {
    if (run.offset == -1 && run.rows == 0) continue;
    if (run.offset < 0 || run.rows < 0 ||
        static_cast<hsize_t>(run.offset) + static_cast<hsize_t>(run.rows) > rows)
      Bad(path, "runs.trajectory_offset",
          fmt::format("run {} ({}): rows {} .. {} outside the {} stored", run.record.run_index,
                      run.record.governor, run.offset, run.offset + run.rows, rows));
  }
}

ResultsFile::ResultsFile(const fs::path& path) : impl_(std::make_unique<Impl>()) {
  internal::QuietHdf5();
  Impl& r = *impl_;
  r.path = path;
  std::error_code ec;
  CheckExists(path.string(), ExitCode::kDataset);
  if (!fs::is_regular_file(path, ec)) Bad(path, "", "is not a regular file");
  if (H5Fis_hdf5(path.c_str()) <= 0) Bad(path, "", "not an HDF5 file");
  r.file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (r.file < 0) Bad(path, "", "cannot open as HDF5");
  const internal::H5Reader rd(path.string(), ExitCode::kDataset);
  r.ReadInfo(rd);
  r.ReadRuns();
  r.CheckRunsBound(rd);
  r.CheckTrajectoryArrays(rd);
}

ResultsFile::~ResultsFile() = default;
ResultsFile::ResultsFile(ResultsFile&&) noexcept = default;
ResultsFile& ResultsFile::operator=(ResultsFile&&) noexcept = default;

const ResultsInfo& ResultsFile::info() const { return impl_->info; }
const std::vector<ResultsRun>& ResultsFile::runs() const { return impl_->runs; }

long ResultsFile::Find(const std::string& governor, std::uint64_t run_index) const {
  const auto it = impl_->index.find({governor, run_index});
  return it == impl_->index.end() ? -1 : static_cast<long>(it->second);
}

record::TrajectoryTable ResultsFile::Trajectory(std::size_t i) const {
  const Impl& r = *impl_;
  const ResultsRun& run = r.runs.at(i);
  if (run.offset < 0)
    throw InputError(r.path.string(),
                     fmt::format("run {} ({})", run.record.run_index, run.record.governor),
                     fmt::format("its trajectory is not kept (retain = {}): fly the campaign "
                                 "with --retain full",
                                 r.info.retain));
  const hsize_t n = static_cast<hsize_t>(run.rows);
  record::TrajectoryTable t;
  t.values.resize(n * record::kTrajectoryColumns);
  std::vector<double> buf;
  std::vector<std::vector<double>> vnb;  // the stored VNB columns, checked below
  for (const record::TrajectoryColumn& c : record::TrajectoryColumns()) {
    if (n == 0) continue;
    const std::string name = std::string("trajectories/") + c.name;
    H5Handle d{H5Dopen2(r.file, name.c_str(), H5P_DEFAULT), H5Dclose};
    H5Handle fspace{H5Dget_space(d.id), H5Sclose};
    const int rank = c.width == 1 ? 1 : 2;
    const hsize_t start[2] = {static_cast<hsize_t>(run.offset), 0};
    const hsize_t count[2] = {n, static_cast<hsize_t>(c.width)};
    Check(H5Sselect_hyperslab(fspace.id, H5S_SELECT_SET, start, nullptr, count, nullptr), name);
    H5Handle mspace{H5Screate_simple(rank, count, nullptr), H5Sclose};
    buf.resize(n * static_cast<std::size_t>(c.width));
    if (H5Dread(d.id, H5T_NATIVE_DOUBLE, mspace.id, fspace.id, H5P_DEFAULT, buf.data()) < 0)
      Bad(r.path, name, "cannot read (damaged chunk?)");
    if (c.first < 0) {
      vnb.push_back(buf);
      continue;
    }
    for (hsize_t k = 0; k < n; ++k)
      std::copy(buf.data() + k * c.width, buf.data() + (k + 1) * c.width,
                t.values.data() + k * record::kTrajectoryColumns + c.first);
  }
  // Every reader gets what inspect approves: the ECI columns hash to the record's
  // trajectory_sha256, and the VNB columns are their rotation, bit for bit.
  const std::string where =
      fmt::format("trajectories (run {}, {})", run.record.run_index, run.record.governor);
  const std::string h = record::TrajectorySha256(t);
  if (h != run.record.trajectory_sha256)
    Bad(r.path, where,
        fmt::format("hash {} differs from the record's trajectory_sha256 {}: the values were "
                    "changed or damaged",
                    h.substr(0, 12), run.record.trajectory_sha256.substr(0, 12)));
  std::size_t v = 0;
  for (const record::TrajectoryColumn& c : record::TrajectoryColumns()) {
    if (c.first >= 0 || n == 0) continue;
    const std::vector<double>& stored = vnb[v++];
    for (hsize_t k = 0; k < n; ++k) {
      const State rel = record::RelativeVnbOfRow(t.row(k), r.info.mu_km3_s2);
      for (int e = 0; e < 3; ++e) {
        const double want = record::Canonical(rel[(c.first == -1 ? 0 : 3) + e]);
        const double have = stored[k * 3 + static_cast<std::size_t>(e)];
        if (std::bit_cast<std::uint64_t>(want) != std::bit_cast<std::uint64_t>(have))
          Bad(r.path, fmt::format("{} {}", where, c.name),
              fmt::format("row {}: {} is not the rotation of the ECI states ({}): the values "
                          "were changed or damaged",
                          k, have, want));
      }
    }
  }
  return t;
}

std::string ResultsFile::Validate() const {
  const Impl& r = *impl_;
  long kept = 0;
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    const ResultsRun& run = r.runs[i];
    if (run.offset < 0) continue;
    ++kept;
    Trajectory(i);  // checks the hash and the VNB columns
  }
  std::map<std::string, std::pair<int, int>> per;  // governor -> runs, successes
  for (const ResultsRun& run : r.runs) {
    auto& p = per[run.record.governor];
    ++p.first;
    p.second += run.record.success ? 1 : 0;
  }
  std::string out = fmt::format(
      "{}: ltsg results (schema {}), {} of scenario {} ({}), seed {}\n  runs table: {} rows "
      "({} members); trajectories: {} kept, {} rows each array (retain {})\n",
      r.path.string(), kResultsSchemaVersion, r.info.kind, r.info.scenario,
      r.info.scenario_hash.substr(0, 12), r.info.seed, r.runs.size(), Members().size() + 2, kept,
      r.total_rows, r.info.retain);
  for (const auto& [g, p] : per)
    out += fmt::format("  {}: {} runs, {} succeeded\n", g, p.first, p.second);
  out +=
      "  the runs table hashes to results_sha256; every kept trajectory's SHA-256 matches its "
      "record and its VNB arrays are the rotation of its ECI states\n";
  return out;
}

bool IsResultsFile(const fs::path& path) {
  internal::QuietHdf5();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || H5Fis_hdf5(path.c_str()) <= 0) return false;
  H5Handle f{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (f.id < 0 || H5Aexists(f.id, "format") <= 0) return false;
  try {
    return internal::H5Reader(path.string(), ExitCode::kDataset).StringAttr(f.id, "format") ==
           kFormat;
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace ltsg::io
