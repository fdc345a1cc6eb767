// SPDX-License-Identifier: MIT
// The worker pool shared by campaigns and datasets: independent tasks on J threads, progress
// after each, cooperative cancellation, the first exception rethrown. Results never depend on J
// because each task writes its own record.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>

#include "ltsg/common/errors.hpp"
#include "ltsg/io/campaign.hpp"

namespace ltsg::io::internal {

/// Runs task(i) for i in [0, n) on `jobs` threads (<= 0: all cores). Stops scheduling new tasks
/// when *cancel becomes true. Calls progress with done = already_done + finished tasks after
/// each task (serialized). Rethrows the first exception once every thread has stopped.
/// Returns the number of tasks finished.
std::size_t RunTasks(std::size_t n,
                     int jobs,
                     const std::atomic<bool>* cancel,
                     int already_done,
                     int total,
                     const std::function<void(std::size_t)>& task,
                     const std::function<void(const CampaignProgress&)>& progress);

/// Returns the program's identity for manifests: program, version, git commit, compiler, build.
nlohmann::ordered_json ProgramIdentity();

/// Largest scenario, configuration, manifest or record file read whole, bytes (the shipped ones
/// are under 10 KB; a model's weights are read in full too, hence the margin).
inline constexpr std::uintmax_t kMaxTextFileBytes = 64u << 20;

/// Throws InputError (with `code`) unless `path` is a regular file of at most max_bytes: a FIFO,
/// a device or a directory is refused at once, before anything opens it (an open would block or
/// read for ever).
void CheckRegularFile(const std::string& path,
                      ExitCode code,
                      std::uintmax_t max_bytes = kMaxTextFileBytes);

/// Reads a whole regular file (CheckRegularFile first). Throws IoError when it cannot be opened.
std::string ReadTextFile(const std::string& path, ExitCode code = ExitCode::kInput);

}  // namespace ltsg::io::internal
