// SPDX-License-Identifier: MIT
// One writer per output (README, "Outputs"): an exclusive advisory lock held for a whole job, and
// the atomic replacement of an output directory by a fully written one.
#pragma once

#include <string>

namespace ltsg::io {

/// An exclusive flock(2) on `<parent>/.<name>.lock` (beside the output, so the output itself can
/// be replaced atomically), held until destruction. The lock file records its holder and is left
/// in place: removing it would race with the next writer. `role` tells shards of one job apart
/// (they may share an output: "shard-0-of-4"); "" for the whole output.
class OutputLock {
 public:
  /// Takes the lock without waiting. Throws InputError (exit 2) naming the output and the holder
  /// (pid, host, start time, command) when another job holds it; IoError when it cannot be made.
  OutputLock(const std::string& output, const std::string& command, const std::string& role = "");
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  /// Path of the lock file.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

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

}  // namespace ltsg::io
