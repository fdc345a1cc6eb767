// SPDX-License-Identifier: MIT
// One writer per output (README, "Outputs"): an exclusive advisory lock held for a whole job.
// Replacing an output directory in one step is io::StagingDir (ltsg/io/files.hpp).
#pragma once

#include <string>

namespace ltsg::run {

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

}  // namespace ltsg::run
