// SPDX-License-Identifier: MIT
// Reading input files safely and naming the program in manifests (README "Outputs").
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "ltsg/common/errors.hpp"

namespace ltsg::io {

/// Largest scenario, configuration, manifest or record file read whole, bytes (the shipped ones
/// are under 10 KB; a model's weights are read in full too, hence the margin).
inline constexpr std::uintmax_t kMaxTextFileBytes = 64u << 20;

/// Throws InputError (with `code`) unless `path` is a regular file of at most max_bytes: a FIFO,
/// a device or a directory is refused at once, before anything opens it (an open would block or
/// read for ever).
void CheckRegularFile(const std::string& path,
                      ExitCode code,
                      std::uintmax_t max_bytes = kMaxTextFileBytes);

/// Throws InputError (with `code`) unless `path` exists, naming why it cannot be reached: "no
/// such file", a symlink loop, a symlink to nothing, or the system's reason.
void CheckExists(const std::string& path, ExitCode code);

/// Writes `content` to `path` through a temporary file in the same directory, flushed and
/// renamed over the target, so readers never see a partial file. Throws IoError on failure.
void WriteFileAtomic(const std::string& path, std::string_view content);

/// Reads a whole regular file (CheckRegularFile first). Throws IoError when it cannot be opened.
std::string ReadTextFile(const std::filesystem::path& path, ExitCode code = ExitCode::kInput);

/// For a failed write to `path`: "; N MB free of M MB on the file system of DIR" (the disk
/// named, so that a full one is recognized), or "" when that cannot be told.
std::string DiskNote(const std::string& path);

/// `<parent>/.<name><suffix>` for the output `output` ("out/" names "out"): where its lock and
/// its staging directory go, beside it, so that the output itself can be replaced atomically.
std::filesystem::path SiblingPath(const std::string& output, const std::string& suffix);

/// A directory built beside `dir` (`<parent>/.<name>.tmp.<pid>`) that replaces it in one step
/// once complete; removed on destruction if never committed (an error midway leaves nothing).
class StagingDir {
 public:
  explicit StagingDir(const std::string& dir);
  ~StagingDir();
  StagingDir(const StagingDir&) = delete;
  StagingDir& operator=(const StagingDir&) = delete;

  const std::string& path() const { return path_; }
  /// Replaces `dir` by the staging directory (renameat2 RENAME_EXCHANGE when `dir` exists, then
  /// the old content is removed; a plain rename otherwise): a reader sees the old directory or
  /// the new one, never a mix. Throws IoError.
  void Commit();

 private:
  std::string dir_;
  std::string path_;
  bool committed_ = false;
};

/// The program's identity for manifests, as a JSON object: program, version, git commit,
/// compiler, build type.
std::string ProgramIdentityJson();

}  // namespace ltsg::io
