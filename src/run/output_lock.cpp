// SPDX-License-Identifier: MIT
#include "ltsg/run/output_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"

namespace ltsg::run {
namespace {

namespace fs = std::filesystem;

std::string Host() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "?";
  return buf;
}

std::string Now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string ReadHolder(int fd) {
  char buf[1024] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  while (!s.empty() && (s.back() == '\n' || s.back() == '\0')) s.pop_back();
  return s.empty() ? "an unknown process" : s;
}

}  // namespace

OutputLock::OutputLock(const std::string& output,
                       const std::string& command,
                       const std::string& role) {
  std::string suffix = role.empty() ? std::string() : fmt::format(".{}", role);
  suffix += ".lock";
  const fs::path lock = io::SiblingPath(output, suffix);
  std::error_code ec;
  fs::create_directories(lock.parent_path(), ec);
  path_ = lock.string();
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw IoError(fmt::format("{}: cannot create the lock file: {}", path_, std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = ReadHolder(fd_);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw InputError(output, "--out",
                       fmt::format("is being written by another job ({}); an output belongs to "
                                   "one job at a time: wait for it, or choose another --out",
                                   holder));
    throw IoError(fmt::format("{}: cannot lock: {}", path_, std::strerror(err)));
  }
  const std::string holder =
      fmt::format("pid {} on {} since {}: {}\n", ::getpid(), Host(), Now(), command);
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, holder.data(), holder.size(), 0) != static_cast<ssize_t>(holder.size())) {
    // The lock holds without the note; the next writer just cannot name us.
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the descriptor releases the flock
}

}  // namespace ltsg::run
