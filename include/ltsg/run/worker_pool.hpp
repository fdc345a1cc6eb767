// SPDX-License-Identifier: MIT
// The worker pool shared by campaigns and datasets: independent tasks on J threads, progress
// after each, cooperative cancellation, the first exception rethrown. Results never depend on J
// because each task writes its own record.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace ltsg::run {

/// Progress of a job made of independent tasks (a campaign's runs, a dataset's trajectories).
struct Progress {
  int done = 0;     ///< tasks finished (resumed ones included)
  int total = 0;    ///< tasks this process is responsible for
  int resumed = 0;  ///< tasks found finished at start
  double elapsed_s = 0.0;
};
using CampaignProgress = Progress;

/// Thrown by a task that stopped midway because the job was cancelled: RunTasks counts the
/// task as not finished (to be run again on resume), not as an error.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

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
                     const std::function<void(const Progress&)>& progress);

/// Parses a shard "I/M" (0 <= I < M) of --shard. Throws InputError naming the flag otherwise.
void ParseShard(const std::string& text, int* index, int* count);

}  // namespace ltsg::run
