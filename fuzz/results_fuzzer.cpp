// SPDX-License-Identifier: MIT
// libFuzzer target: results.h5 as ltsg reads it (inspect, report, merge, the Python readers).
// HDF5's own parser is not ours and is not fuzzed: every input edits one thing of a well-formed
// results.h5 made at start (a value of a trajectory array, an attribute, a member of the runs
// table) and ResultsFile must refuse the edit with an InputError, or accept it when it changed
// nothing. A crash, a hang or another exception is a finding.
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "ltsg/common/errors.hpp"
#include "ltsg/io/results_file.hpp"

namespace {

namespace fs = std::filesystem;
using ltsg::io::ResultsFile;

constexpr int kRows = 20;  // rows of the template's one trajectory

// A mission's results.h5: one run of "tsg" with a trajectory on a circular 7000 km orbit.
fs::path Template() {
  const fs::path path =
      fs::temp_directory_path() / ("ltsg_results_fuzzer_" + std::to_string(::getpid()) + ".h5");
  ltsg::record::TrajectoryTable t;
  t.values.assign(static_cast<std::size_t>(kRows) * ltsg::record::kTrajectoryColumns, 0.0);
  const double mu = 398600.4418, r = 7000.0, v = std::sqrt(mu / r);
  for (int i = 0; i < kRows; ++i) {
    double* row = t.values.data() + static_cast<std::size_t>(i) * ltsg::record::kTrajectoryColumns;
    const double a = 1e-3 * i;
    row[0] = i;
    const double chief[6] = {r * std::cos(a),  r * std::sin(a), 0,
                             -v * std::sin(a), v * std::cos(a), 0};
    for (int k = 0; k < 6; ++k) {
      row[1 + k] = chief[k];
      row[7 + k] = chief[k] + (k < 3 ? 1.0 - 0.01 * i : 1e-3);
      row[13 + k] = chief[k];
    }
  }
  ltsg::record::RunRecord rec;
  rec.governor = "tsg";
  rec.status = ltsg::sim::MissionStatus::kSuccess;
  rec.success = true;
  rec.scenario_hash = std::string(64, 'a');
  rec.trajectory_sha256 = ltsg::record::TrajectorySha256(t);
  ltsg::io::ResultsInfo info;
  info.kind = "mission";
  info.scenario = "fuzz";
  info.scenario_hash = rec.scenario_hash;
  info.runs = 1;
  info.governors = {"tsg"};
  info.retain = "full";
  info.mu_km3_s2 = mu;
  ltsg::io::ResultsWriter w(path, info);
  w.Add(rec, &t);
  w.Commit();
  return path;
}

void EditArray(hid_t f, const std::uint8_t* d, std::size_t n) {
  static const char* names[] = {"trajectories/t_s", "trajectories/deputy_eci",
                                "trajectories/chief_eci", "trajectories/rel_position_vnb_km",
                                "trajectories/rel_velocity_vnb_km_s"};
  if (n < 11) return;
  const hid_t ds = H5Dopen2(f, names[d[0] % 5], H5P_DEFAULT);
  const hid_t space = H5Dget_space(ds);
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_ndims(space);
  H5Sget_simple_extent_dims(space, dims, nullptr);
  const hsize_t start[2] = {d[1] % dims[0], rank == 2 ? d[2] % dims[1] : 0};
  const hsize_t count[2] = {1, 1};
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const hid_t mem = H5Screate_simple(1, count, nullptr);
  double value = 0.0;
  std::memcpy(&value, d + 3, sizeof value);
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, &value);
  H5Sclose(mem);
  H5Sclose(space);
  H5Dclose(ds);
}

void EditAttribute(hid_t f, const std::uint8_t* d, std::size_t n) {
  static const char* objects[] = {"/", "runs", "trajectories/deputy_eci"};
  static const char* attrs[] = {"units", "frame", "results_sha256", "kind", "governors", "retain"};
  if (n < 2) return;
  const hid_t o = H5Oopen(f, objects[d[0] % 3], H5P_DEFAULT);
  const char* name = attrs[d[1] % 6];
  if (H5Aexists(o, name) > 0) H5Adelete(o, name);
  const std::string value(reinterpret_cast<const char*>(d + 2), n - 2);
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, std::max<std::size_t>(1, value.size()));
  const hid_t s = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(o, name, t, s, H5P_DEFAULT, H5P_DEFAULT);
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  H5Awrite(a, t, padded.data());
  H5Aclose(a);
  H5Sclose(s);
  H5Tclose(t);
  H5Oclose(o);
}

void EditRunsMember(hid_t f, const std::uint8_t* d, std::size_t n) {
  static const char* members[] = {"trajectory_offset", "trajectory_rows", "delta_v_km_s",
                                  "run_index",         "violations",      "success"};
  if (n < 9) return;
  const hid_t ds = H5Dopen2(f, "runs", H5P_DEFAULT);
  const hid_t ftype = H5Dget_type(ds);
  const char* name = members[d[0] % 6];
  const int i = H5Tget_member_index(ftype, name);
  if (i >= 0) {
    const hid_t mtype_file = H5Tget_member_type(ftype, static_cast<unsigned>(i));
    const hid_t native = H5Tget_native_type(mtype_file, H5T_DIR_DEFAULT);
    const std::size_t size = H5Tget_size(native);
    const hid_t t = H5Tcreate(H5T_COMPOUND, size);
    H5Tinsert(t, name, 0, native);
    std::vector<unsigned char> v(size, 0);
    std::memcpy(v.data(), d + 1, std::min<std::size_t>(size, 8));
    H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Tclose(t);
    H5Tclose(native);
    H5Tclose(mtype_file);
  }
  H5Tclose(ftype);
  H5Dclose(ds);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fs::path base = Template();
  static const fs::path work = fs::path(base).replace_extension(".work.h5");
  if (size < 1) return 0;
  fs::copy_file(base, work, fs::copy_options::overwrite_existing);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(work.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return 0;
  switch (data[0] % 3) {
    case 0:
      EditArray(f, data + 1, size - 1);
      break;
    case 1:
      EditAttribute(f, data + 1, size - 1);
      break;
    default:
      EditRunsMember(f, data + 1, size - 1);
  }
  H5Fclose(f);
  try {
    const ResultsFile r(work);
    (void)r.Validate();
  } catch (const ltsg::InputError&) {
  }
  return 0;
}
