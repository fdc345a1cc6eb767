// SPDX-License-Identifier: MIT
// What the ltsg and ltsg-train programs share: the command line, the cancel flag, the progress
// line, and the one catch site that maps error classes to exit codes (STYLE §4).
#include <fmt/core.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>

#include "commands.hpp"
#include "ltsg/build_info.hpp"
#include "ltsg/common/errors.hpp"

namespace ltsg::apps {
namespace {
std::string g_command_line;
}  // namespace

const std::string& CommandLine() { return g_command_line; }

std::atomic<bool> g_cancel{false};
extern "C" void OnSignal(int) { g_cancel.store(true); }

const char* HelpFooter() {
  return "Exit codes: 0 success (a mission's own outcome is in its summary.json), 1 internal\n"
         "error, 2 bad input (scenario file, flag, infeasible start), 3 model file, 4 dataset,\n"
         "5 I/O, 6 a mission failed under --fail-on-mission-failure, 130 interrupted (resume\n"
         "with --resume). Documentation: README.md and docs/ of the source, or man ltsg.";
}

Progress::Progress(std::string label, bool quiet)
    : label_(std::move(label)), quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}

void Progress::Report(int done, int total, int resumed, double elapsed_s) {
  if (quiet_ || total == 0) return;
  const int fresh = done - resumed;
  const double rate = elapsed_s > 0 ? fresh / elapsed_s : 0.0;
  const double eta = rate > 0 ? (total - done) / rate : 0.0;
  if (tty_) {
    const int width = 30;
    const int filled = width * done / total;
    fmt::print(stderr, "\r{} [{}{}] {}/{}  {:.2f}/s  ETA {:.0f} s   ", label_,
               std::string(static_cast<std::size_t>(filled), '#'),
               std::string(static_cast<std::size_t>(width - filled), '.'), done, total, rate, eta);
    if (done == total) fmt::print(stderr, "\n");
  } else {
    const int every = std::max(1, total / 20);
    if (done == total || done % every == 0 || done == resumed) {
      fmt::print(stderr, "{}: {}/{} ({} resumed), {:.2f}/s, ETA {:.0f} s\n", label_, done, total,
                 resumed, rate, eta);
    }
  }
}

int RunProgram(const char* program,
               CLI::App& app,
               const std::vector<Command>& commands,
               int argc,
               char** argv) {
  for (int i = 0; i < argc; ++i) g_command_line += (i ? " " : "") + std::string(argv[i]);
  app.set_version_flag("--version", fmt::format("{} {} ({})", program, kVersion, GitCommit()));
  app.footer(HelpFooter());
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return static_cast<int>(ExitCode::kInput);
  }
  try {
    for (const Command& c : commands) {
      if (c.app == &app || c.app->parsed()) return c.run();
    }
    return static_cast<int>(ExitCode::kInput);
  } catch (const InputError& e) {
    fmt::print(stderr, "ltsg: error: {}\n", e.what());
    return static_cast<int>(e.code());
  } catch (const IoError& e) {
    fmt::print(stderr, "ltsg: I/O error: {}\n", e.what());
    return static_cast<int>(ExitCode::kIo);
  } catch (const std::filesystem::filesystem_error& e) {
    fmt::print(stderr, "ltsg: I/O error: {}\n", e.what());
    return static_cast<int>(ExitCode::kIo);
  } catch (const std::exception& e) {
    fmt::print(stderr, "ltsg: internal error: {}\n", e.what());
    return static_cast<int>(ExitCode::kRuntime);
  }
}

}  // namespace ltsg::apps
