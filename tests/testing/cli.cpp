// SPDX-License-Identifier: MIT
#include "testing/cli.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>

namespace ltsg::testing {

CliRun RunShell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe != nullptr && fgets(buf.data(), buf.size(), pipe) != nullptr) out += buf.data();
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void ExpectExit(const CliRun& run, int code, std::initializer_list<const char*> words) {
  EXPECT_EQ(run.exit_code, code) << run.output;
  for (const char* w : words)
    EXPECT_NE(run.output.find(w), std::string::npos) << w << ": " << run.output;
}

void TempDirTest::SetUp() {
  dir_ = std::filesystem::temp_directory_path() /
         ("ltsg_" + prefix_ + "_" +
          std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
          std::to_string(::getpid()));
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_);
}

void TempDirTest::TearDown() { std::filesystem::remove_all(dir_); }

}  // namespace ltsg::testing
