// SPDX-License-Identifier: MIT
#include "ltsg/run/output_path.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "ltsg/common/errors.hpp"

namespace ltsg::run {
namespace {

namespace fs = std::filesystem;

const char* KindOf(mode_t mode) {
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISREG(mode)) return "a regular file";
  return "not a regular file or directory";
}

}  // namespace

std::string ResolveOutput(const std::string& path, std::string_view flag, OutputShape shape) {
  const std::string f(flag);
  if (path.empty())
    throw InputError(f, "", "an empty path: name the output (nothing falls back to a default)");
  std::string resolved = path;
  struct stat lst {};
  if (::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
    std::error_code ec;
    const fs::path target = fs::canonical(path, ec);
    if (ec) {
      const bool loop = ec.value() == ELOOP;
      throw InputError(path, f,
                       loop ? std::string("is a symlink loop: refused")
                            : fmt::format("is a symlink to nothing ({}): point it at a directory "
                                          "or file, or name another output",
                                          fs::read_symlink(path, ec).string()));
    }
    resolved = target.string();
  }
  struct stat st {};
  if (::stat(resolved.c_str(), &st) != 0) {
    if (errno == ELOOP) throw InputError(path, f, "lies under a symlink loop: refused");
    return resolved;  // a new output: its parent is made when it is written
  }
  const bool want_dir = shape == OutputShape::kDirectory;
  if (want_dir ? S_ISDIR(st.st_mode) : S_ISREG(st.st_mode)) return resolved;
  throw InputError(path, f,
                   fmt::format("is {}, expected {}: refused, nothing was written (an output "
                               "replaces only a {} of ours)",
                               KindOf(st.st_mode), want_dir ? "a directory" : "a regular file",
                               want_dir ? "directory" : "file"));
}

std::string PathComponent(std::string_view name) {
  std::string out;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '+' || c == '-';
    out.push_back(ok ? c : '_');
  }
  const std::size_t first = out.find_first_not_of('.');
  out = first == std::string::npos ? std::string() : out.substr(first);
  return out.empty() ? std::string("unnamed") : out;
}

void CheckInputsOutside(const std::string& dir,
                        const std::vector<std::string>& inputs,
                        std::string_view flag) {
  std::error_code ec;
  const fs::path d = fs::weakly_canonical(dir, ec);
  if (ec) return;
  for (const std::string& in : inputs) {
    if (in.empty()) continue;
    const fs::path p = fs::weakly_canonical(in, ec);
    if (ec) continue;
    const auto [end, _] = std::mismatch(d.begin(), d.end(), p.begin(), p.end());
    if (end == d.end())
      throw InputError(dir, std::string(flag),
                       fmt::format("holds {}, an input of this command: replacing the directory "
                                   "would delete it; choose another output",
                                   in));
  }
}

bool AbsentOrEmpty(const std::string& dir) {
  std::error_code ec;
  return !fs::exists(dir, ec) || (fs::is_directory(dir, ec) && fs::is_empty(dir, ec));
}

}  // namespace ltsg::run
