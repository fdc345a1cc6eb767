// SPDX-License-Identifier: MIT
// Running commands from tests as a user would, and a fresh directory per test.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <initializer_list>
#include <string>

namespace ltsg::testing {

/// A command's exit code (-1 when it died of a signal) and what it printed, stdout and stderr.
struct CliRun {
  int exit_code;
  std::string output;
};

/// Runs `command` through /bin/sh, capturing both streams.
CliRun RunShell(const std::string& command);

/// The whole content of a file ("" when it cannot be read).
std::string ReadFile(const std::filesystem::path& path);

/// Checks exit code `code` and that the output names every one of `words`.
void ExpectExit(const CliRun& run, int code, std::initializer_list<const char*> words);

/// A fixture with a fresh directory per test (`<tmp>/ltsg_<prefix>_<test>_<pid>`), removed after.
class TempDirTest : public ::testing::Test {
 protected:
  explicit TempDirTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override;
  void TearDown() override;
  /// A path inside the directory.
  std::string P(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace ltsg::testing
