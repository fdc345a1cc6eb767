// SPDX-License-Identifier: MIT
// HDF5 helpers shared by the dataset and model files: RAII handles, deterministic writers
// (no timestamps) and a validating reader.
#pragma once

#include <fcntl.h>
#include <fmt/format.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "ltsg/common/errors.hpp"

namespace ltsg::io::internal {

struct H5Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~H5Handle() {
    if (id >= 0) close(id);
  }
};

/// Called before every use of HDF5: its automatic error printing off (errors become IoError or
/// InputError here), and its exit-time cleanup off. After a failed write (a full disk) HDF5 1.10
/// keeps a half-closed file in its tables and its atexit handler crashes on it (SIGSEGV after
/// the I/O error was reported); the process's files are closed by the kernel at exit anyway.
inline void QuietHdf5() {
  static const bool once = [] {
    H5dont_atexit();  // must precede the library's initialization, hence first
    return true;
  }();
  (void)once;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

inline void Check(herr_t status, const std::string& what) {
  if (status < 0) throw IoError("HDF5: " + what + " failed");
}

inline void WriteArray(
    hid_t group, const char* name, hid_t type, const std::vector<hsize_t>& dims, const void* data) {
  H5Handle space{H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose};
  H5Handle dcpl{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
  Check(H5Pset_obj_track_times(dcpl.id, false), "track times");  // deterministic bytes
  H5Handle ds{H5Dcreate2(group, name, type, space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) throw IoError(std::string("HDF5: cannot create dataset ") + name);
  const bool empty = std::any_of(dims.begin(), dims.end(), [](hsize_t d) { return d == 0; });
  if (!empty) Check(H5Dwrite(ds.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
}

inline void WriteAttr(hid_t obj, const char* name, hid_t type, const void* data) {
  H5Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  H5Handle a{H5Acreate2(obj, name, type, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  Check(H5Awrite(a.id, type, data), name);
}

inline void WriteStringAttr(hid_t obj, const char* name, const std::string& value) {
  H5Handle t{H5Tcopy(H5T_C_S1), H5Tclose};
  Check(H5Tset_size(t.id, std::max<std::size_t>(1, value.size())), "string size");
  WriteAttr(obj, name, t.id, value.c_str());
}

inline hid_t CreateGroup(hid_t file, const char* name) {
  H5Handle gcpl{H5Pcreate(H5P_GROUP_CREATE), H5Pclose};
  Check(H5Pset_obj_track_times(gcpl.id, false), "track times");
  return H5Gcreate2(file, name, H5P_DEFAULT, gcpl.id, H5P_DEFAULT);
}

/// Closes `file` and checks it: HDF5 writes much of a file at close, so a full disk often shows
/// only here. Throws IoError naming `path`.
inline void CloseChecked(H5Handle& file, const std::string& path) {
  const herr_t closed = H5Fclose(file.id);
  file.id = -1;
  if (closed < 0) throw IoError(path + ": HDF5: close failed (is the disk full?)");
}

/// Flushes `path` to the disk (after its writer closed it). Throws IoError with the reason.
inline void FsyncChecked(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw IoError(path + ": fsync failed: " + std::strerror(err));
  }
  if (::close(fd) != 0) throw IoError(path + ": close failed: " + std::strerror(errno));
}

/// Validating reader: every problem is an InputError naming the file and the field.
class H5Reader {
 public:
  H5Reader(std::string path, ExitCode code) : path_(std::move(path)), code_(code) {}
  const std::string& path() const { return path_; }

  bool HasAttr(hid_t obj, const char* name) const { return H5Aexists(obj, name) > 0; }

  template <typename T>
  T NumberAttr(hid_t obj, const char* name, hid_t mem_type, H5T_class_t cls) const {
    if (!HasAttr(obj, name)) Bad(std::string("attribute ") + name, "missing");
    H5Handle a{H5Aopen(obj, name, H5P_DEFAULT), H5Aclose};
    H5Handle t{H5Aget_type(a.id), H5Tclose};
    if (H5Tget_class(t.id) != cls) Bad(std::string("attribute ") + name, "wrong type");
    T v{};
    Check(H5Aread(a.id, mem_type, &v), name);
    return v;
  }

  std::string StringAttr(hid_t obj, const char* name) const {
    if (!HasAttr(obj, name)) Bad(std::string("attribute ") + name, "missing");
    H5Handle a{H5Aopen(obj, name, H5P_DEFAULT), H5Aclose};
    H5Handle t{H5Aget_type(a.id), H5Tclose};
    if (H5Tget_class(t.id) != H5T_STRING || H5Tis_variable_str(t.id) > 0)
      Bad(std::string("attribute ") + name, "expected a fixed-length string");
    const std::size_t n = H5Tget_size(t.id);
    std::string s(n, '\0');
    Check(H5Aread(a.id, t.id, s.data()), name);
    return s.substr(0, std::strlen(s.c_str()));
  }

  // Reads dataset `name` of the given class and element size with the expected shape
  // (a 0 entry in `shape` means "any", returned through *rows).
  template <typename T>
  std::vector<T> Array(hid_t file,
                       const std::string& name,
                       hid_t mem_type,
                       H5T_class_t cls,
                       std::vector<hsize_t> shape,
                       hsize_t* rows = nullptr) const {
    if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0) Bad(name, "missing dataset");
    H5Handle ds{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
    if (ds.id < 0) Bad(name, "not a dataset");
    H5Handle t{H5Dget_type(ds.id), H5Tclose};
    if (H5Tget_class(t.id) != cls || H5Tget_size(t.id) != sizeof(T))
      Bad(name, fmt::format("wrong element type (expected {}-byte {})", sizeof(T),
                            cls == H5T_FLOAT ? "float" : "integer"));
    H5Handle sp{H5Dget_space(ds.id), H5Sclose};
    const int rank = H5Sget_simple_extent_ndims(sp.id);
    if (rank != static_cast<int>(shape.size()))
      Bad(name, fmt::format("expected rank {}, got {}", shape.size(), rank));
    std::vector<hsize_t> dims(shape.size());
    H5Sget_simple_extent_dims(sp.id, dims.data(), nullptr);
    hsize_t total = 1;
    for (std::size_t i = 0; i < dims.size(); ++i) {
      if (shape[i] != 0 && dims[i] != shape[i])
        Bad(name, fmt::format("dimension {}: expected {}, got {}", i, shape[i], dims[i]));
      total *= dims[i];
    }
    if (rows != nullptr) *rows = dims.empty() ? 0 : dims[0];
    // The declared size is checked against what the file stores before anything is allocated:
    // an 8 KB file declaring 4e9 samples is refused, not answered with bad_alloc.
    const double bytes = static_cast<double>(total) * static_cast<double>(sizeof(T));
    H5Handle dcpl{H5Dget_create_plist(ds.id), H5Pclose};
    const bool filtered = dcpl.id >= 0 && H5Pget_nfilters(dcpl.id) > 0;
    const double stored = static_cast<double>(H5Dget_storage_size(ds.id));
    // Compressed data may expand; by more than this it is not ours (or not sane).
    constexpr double kMaxExpansion = 1000.0;
    if (bytes > 0 && (filtered ? bytes > kMaxExpansion * stored : bytes > stored))
      Bad(name, fmt::format("declares {} elements ({:.3g} bytes) but the file stores {:.3g} bytes "
                            "for it: truncated, or its dimensions were edited",
                            total, bytes, stored));
    std::vector<T> out(total);
    if (total > 0) Check(H5Dread(ds.id, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), name);
    return out;
  }

 private:
  [[noreturn]] void Bad(const std::string& field, const std::string& why) const {
    throw InputError(path_, field, why, code_);
  }
  std::string path_;
  ExitCode code_;
};

}  // namespace ltsg::io::internal
