// SPDX-License-Identifier: MIT
#include "ltsg/io/files.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ltsg/build_info.hpp"
#include "ltsg/common/errors.hpp"

namespace ltsg::io {

std::string ProgramIdentityJson() {
  nlohmann::ordered_json j;
  j["program"] = "ltsg";
  j["version"] = kVersion;
  j["git_commit"] = GitCommit();
  j["compiler"] = kCompiler;
  j["build_type"] = kBuildType;
  return j.dump();
}

std::string DiskNote(const std::string& path) {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  struct statvfs vfs {};
  if (::statvfs(dir.c_str(), &vfs) != 0) return "";
  const double unit = static_cast<double>(vfs.f_frsize) / 1e6;
  return fmt::format("; {:.1f} MB free of {:.1f} MB on the file system of {}",
                     unit * static_cast<double>(vfs.f_bavail),
                     unit * static_cast<double>(vfs.f_blocks), dir.string());
}

void CheckExists(const std::string& path, ExitCode code) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) return;
  const int err = errno;
  struct stat lst {};
  if (err == ELOOP) throw InputError(path, "", "is a symlink loop (or lies under one)", code);
  if (err == ENOENT && ::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode))
    throw InputError(path, "", "is a symlink to nothing", code);
  if (err == ENOENT || err == ENOTDIR) throw InputError(path, "", "no such file", code);
  throw InputError(path, "", std::string("cannot be reached: ") + std::strerror(err), code);
}

void CheckRegularFile(const std::string& path, ExitCode code, std::uintmax_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) CheckExists(path, code);
  if (!S_ISREG(st.st_mode))
    throw InputError(path, "",
                     S_ISDIR(st.st_mode) ? "is a directory, expected a file"
                                         : "is not a regular file (a FIFO, socket or device): "
                                           "refused before reading, expected a file",
                     code);
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw InputError(path, "",
                     "is " + std::to_string(st.st_size) + " bytes, more than the " +
                         std::to_string(max_bytes) + " such a file may have",
                     code);
}

std::string ReadTextFile(const std::filesystem::path& file, ExitCode code) {
  const std::string path = file.string();
  CheckRegularFile(path, code);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot be opened for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

void WriteFileAtomic(const std::string& path, std::string_view content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path tmp =
      target.parent_path() / fmt::format(".{}.tmp.{}", target.filename().string(), ::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    throw IoError(
        fmt::format("{}: cannot create: {}{}", tmp.string(), std::strerror(err), DiskNote(path)));
  }
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw IoError(
          fmt::format("{}: write failed: {}{}", path, std::strerror(err), DiskNote(path)));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  const int synced = ::fsync(fd) == 0 ? 0 : errno;
  const int closed = ::close(fd) == 0 ? 0 : errno;
  if (synced != 0 || closed != 0) {
    const int err = synced != 0 ? synced : closed;
    ::unlink(tmp.c_str());
    throw IoError(fmt::format("{}: flush failed: {}{}", path, std::strerror(err), DiskNote(path)));
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw IoError(fmt::format("{}: rename failed: {}", path, std::strerror(err)));
  }
}

namespace fs = std::filesystem;

fs::path SiblingPath(const std::string& output, const std::string& suffix) {
  fs::path p = fs::path(output).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "out/" names "out"
  const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::string name(1, '.');  // appended, not "." + ...: GCC 12 warns falsely (-Wrestrict)
  name += p.filename().string();
  name += suffix;
  return parent / name;
}

StagingDir::StagingDir(const std::string& dir) : dir_(dir) {
  const fs::path tmp = SiblingPath(dir, fmt::format(".tmp.{}", ::getpid()));
  std::error_code ec;
  fs::remove_all(tmp, ec);  // left by a killed run of ours
  fs::create_directories(tmp);
  path_ = tmp.string();
}

StagingDir::~StagingDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void StagingDir::Commit() {
  std::error_code ec;
  const fs::path target = fs::path(dir_).lexically_normal();
  if (fs::exists(target, ec)) {
    if (::renameat2(AT_FDCWD, path_.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0)
      throw IoError(
          fmt::format("{}: cannot replace it by {}: {}", dir_, path_, std::strerror(errno)));
    committed_ = true;
    fs::remove_all(path_, ec);  // now the old content
    return;
  }
  if (!target.parent_path().empty()) fs::create_directories(target.parent_path());
  if (std::rename(path_.c_str(), target.c_str()) != 0)
    throw IoError(fmt::format("{}: cannot rename {} to it: {}", dir_, path_, std::strerror(errno)));
  committed_ = true;
}

}  // namespace ltsg::io
