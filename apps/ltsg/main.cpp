// SPDX-License-Identifier: MIT
// ltsg: constrained rendezvous and docking with the (learning-based) Time Shift Governor.
// One catch site maps error classes to exit codes (STYLE §4): input 2, model 3, dataset 4, I/O 5.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <vector>

#include "commands.hpp"
#include "ltsg/build_info.hpp"
#include "ltsg/common/errors.hpp"

namespace ltsg::apps {
namespace {
std::string g_command_line;
}  // namespace
const std::string& CommandLine() { return g_command_line; }
}  // namespace ltsg::apps

namespace {

int Run(int argc, char** argv) {
  using ltsg::ExitCode;
  for (int i = 0; i < argc; ++i)
    ltsg::apps::g_command_line += (i ? " " : "") + std::string(argv[i]);
  CLI::App app{"ltsg: constraint-enforcing rendezvous and docking with the Time Shift Governor"};
  app.set_version_flag("--version", fmt::format("ltsg {} ({})", ltsg::kVersion, ltsg::kGitCommit));
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, ltsg::apps::Runner>> commands;
  auto add = [&](const char* name, const char* help, auto adder) {
    CLI::App* sub = app.add_subcommand(name, help);
    commands.emplace_back(sub, adder(*sub));
  };
  add("simulate", "Fly one mission and write its summary and time histories",
      ltsg::apps::AddSimulateCommand);
  add("gains", "Write the precomputed DTLQ gain schedule as CSV", ltsg::apps::AddGainsCommand);
  add("campaign", "Fly a Monte Carlo campaign of dispersed runs (parallel, resumable, shardable)",
      ltsg::apps::AddCampaignCommand);
  add("merge", "Join the shard directories of one campaign", ltsg::apps::AddMergeCommand);
  add("rerun", "Re-fly one run of a campaign and check it bit for bit",
      ltsg::apps::AddRerunCommand);
  add("dataset", "Generate a training dataset (HDF5) of TSG trajectories",
      ltsg::apps::AddDatasetCommand);
  add("train", "Train the time-shift predictor on a dataset (LibTorch; grid search optional)",
      ltsg::apps::AddTrainCommand);
  add("report", "Figures and report.md of a campaign (--retain full) or a simulate comparison",
      ltsg::apps::AddReportCommand);
  add("inspect", "Validate a dataset or a run record and print what it holds",
      ltsg::apps::AddInspectCommand);
  add("keys", "List every scenario-file key with its type and default", ltsg::apps::AddKeysCommand);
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
    for (auto& [sub, run] : commands) {
      if (sub->parsed()) return run();
    }
    return static_cast<int>(ExitCode::kInput);
  } catch (const ltsg::InputError& e) {
    fmt::print(stderr, "ltsg: error: {}\n", e.what());
    return static_cast<int>(e.code());
  } catch (const ltsg::IoError& e) {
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

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (...) {  // nothing may escape main: report and exit with the runtime code
    std::fputs("ltsg: internal error: unexpected exception\n", stderr);
    return static_cast<int>(ltsg::ExitCode::kRuntime);
  }
}
