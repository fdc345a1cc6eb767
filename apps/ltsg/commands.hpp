// SPDX-License-Identifier: MIT
// Subcommands of the ltsg program; each registers its options and returns a runner.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "ltsg/common/integer_text.hpp"

namespace ltsg::apps {

/// Runs a parsed subcommand and returns the process exit code.
using Runner = std::function<int()>;

Runner AddSimulateCommand(CLI::App& app);
Runner AddGainsCommand(CLI::App& app);
Runner AddKeysCommand(CLI::App& app);
Runner AddCampaignCommand(CLI::App& app);
Runner AddMergeCommand(CLI::App& app);
Runner AddRerunCommand(CLI::App& app);
Runner AddDatasetCommand(CLI::App& app);
Runner AddInspectCommand(CLI::App& app);
Runner AddTrainCommand(CLI::App& app);
Runner AddLearnCommand(CLI::App& app);
Runner AddReportCommand(CLI::App& app);
Runner AddExportGovernorCommand(CLI::App& app);

/// Checks an integer option on its text, before CLI11 converts it (a conversion saturates
/// 2^64 to 2^64 - 1): the value must be an integer in [min, max], named in the message.
template <typename T>
CLI::Validator IntegerIn(T min, T max = std::numeric_limits<T>::max()) {
  return CLI::Validator(
      [min, max](std::string& text) { return IntegerRangeError<T>(text, min, max); },
      "INT in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
}

/// A subcommand's parser node and its runner.
struct Command {
  CLI::App* app;
  Runner run;
};

/// Parses argv into `app` (adding --version, printing "PROGRAM VERSION (COMMIT)", and the
/// exit-code footer), runs the parsed command (or `app` itself when it is one of `commands`) and
/// maps error classes to exit codes.
int RunProgram(const char* program,
               CLI::App& app,
               const std::vector<Command>& commands,
               int argc,
               char** argv);

/// Runs `argv` (argv[0] found on PATH or a path) with `env` ("NAME=VALUE") added to this
/// process's environment, without a shell, and waits. Returns its exit status; throws
/// std::runtime_error when it cannot start. The only subprocess of the CLI (`ltsg report`'s
/// plotting scripts; `ltsg train` replaces the process instead).

/// The exit codes and where the documentation is, printed under every --help.
const char* HelpFooter();

/// Set by SIGINT/SIGTERM: long jobs stop scheduling work and exit 130.
extern std::atomic<bool> g_cancel;
extern "C" void OnSignal(int);

/// Progress of a long job: a bar with rate and ETA on a terminal, a plain line every ~5 % else.
class Progress {
 public:
  Progress(std::string label, bool quiet);
  template <typename P>
  void operator()(const P& p) {
    Report(p.done, p.total, p.resumed, p.elapsed_s);
  }
  void Report(int done, int total, int resumed, double elapsed_s);

 private:
  std::string label_;
  bool quiet_;
  bool tty_;
};

/// The command line as typed, for manifests.
const std::string& CommandLine();

}  // namespace ltsg::apps
