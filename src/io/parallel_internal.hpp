// SPDX-License-Identifier: MIT
// The worker pool shared by campaigns and datasets: independent tasks on J threads, progress
// after each, cooperative cancellation, the first exception rethrown. Results never depend on J
// because each task writes its own record.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>

#include "ltsg/io/campaign.hpp"

namespace ltsg::io::internal {

/// Runs task(i) for i in [0, n) on `jobs` threads (<= 0: all cores). Stops scheduling new tasks
/// when *cancel becomes true. Calls progress with done = already_done + finished tasks after
/// each task (serialized). Rethrows the first exception once every thread has stopped.
/// Returns the number of tasks finished.
std::size_t RunTasks(std::size_t n, int jobs, const std::atomic<bool>* cancel, int already_done,
                     int total, const std::function<void(std::size_t)>& task,
                     const std::function<void(const CampaignProgress&)>& progress);

/// Returns the program's identity for manifests: program, version, git commit, compiler, build.
nlohmann::ordered_json ProgramIdentity();

/// Reads a whole file. Throws IoError when it cannot be opened.
std::string ReadTextFile(const std::string& path);

}  // namespace ltsg::io::internal
