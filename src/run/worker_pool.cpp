// SPDX-License-Identifier: MIT
#include "ltsg/run/worker_pool.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "ltsg/common/errors.hpp"
#include "ltsg/common/integer_text.hpp"

namespace ltsg::run {

std::size_t RunTasks(std::size_t n,
                     int jobs,
                     const std::atomic<bool>* cancel,
                     int already_done,
                     int total,
                     const std::function<void(std::size_t)>& task,
                     const std::function<void(const Progress&)>& progress) {
  const int threads_wanted =
      std::max(1, jobs > 0 ? jobs : static_cast<int>(std::thread::hardware_concurrency()));
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::size_t finished = 0;
  std::exception_ptr error;
  const auto start = std::chrono::steady_clock::now();
  auto report = [&]() {  // caller holds the lock (or no worker runs yet)
    if (progress)
      progress({already_done + static_cast<int>(finished), total, already_done,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  };
  report();
  auto worker = [&]() {
    for (;;) {
      if (cancel != nullptr && cancel->load()) return;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (error) return;
      }
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        task(i);
        std::lock_guard<std::mutex> lock(mutex);
        ++finished;
        report();
      } catch (const Interrupted&) {
        return;
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  const int count = std::min<int>(threads_wanted, static_cast<int>(n));
  threads.reserve(static_cast<std::size_t>(std::max(0, count)));
  for (int t = 0; t < count; ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return finished;
}

void ParseShard(const std::string& text, int* index, int* count) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos)
    throw InputError("--shard", text, "expected I/M, e.g. 0/4 (shard I of M)");
  const std::string i = text.substr(0, slash), m = text.substr(slash + 1);
  const int kMax = std::numeric_limits<int>::max();
  if (const std::string why = IntegerRangeError<int>(m, 1, kMax); !why.empty())
    throw InputError("--shard", text, "M: " + why);
  *count = *ParseInteger<int>(m);
  if (const std::string why = IntegerRangeError<int>(i, 0, *count - 1); !why.empty())
    throw InputError("--shard", text, "I: " + why);
  *index = *ParseInteger<int>(i);
}

}  // namespace ltsg::run
