// SPDX-License-Identifier: MIT
#include <sys/stat.h>

#include <algorithm>
#include <exception>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "io/parallel_internal.hpp"
#include "ltsg/build_info.hpp"
#include "ltsg/common/errors.hpp"

namespace ltsg::io::internal {

std::size_t RunTasks(std::size_t n,
                     int jobs,
                     const std::atomic<bool>* cancel,
                     int already_done,
                     int total,
                     const std::function<void(std::size_t)>& task,
                     const std::function<void(const CampaignProgress&)>& progress) {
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

nlohmann::ordered_json ProgramIdentity() {
  nlohmann::ordered_json j;
  j["program"] = "ltsg";
  j["version"] = kVersion;
  j["git_commit"] = kGitCommit;
  j["compiler"] = kCompiler;
  j["build_type"] = kBuildType;
  return j;
}

void CheckRegularFile(const std::string& path, ExitCode code, std::uintmax_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return;  // the open below reports it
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

std::string ReadTextFile(const std::string& path, ExitCode code) {
  CheckRegularFile(path, code);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot be opened for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

}  // namespace ltsg::io::internal
