// SPDX-License-Identifier: MIT
// ltsg: constrained rendezvous and docking with the (learning-based) Time Shift Governor.
// It links no LibTorch and starts in milliseconds; `ltsg train ARGS` runs the ltsg-train
// program installed beside it (README, "Programs").
#include <fmt/core.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "commands.hpp"
#include "ltsg/common/errors.hpp"

namespace {

// Replaces this process by ltsg-train from the directory of this executable, with the arguments
// after "train" (or "learn" and them); returns only on failure.
int ExecTrain(int argc, char** argv) {
  const bool learn = std::string(argv[1]) == "learn";
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path train =
      (ec ? std::filesystem::path(argv[0]).parent_path() : self.parent_path()) / "ltsg-train";
  std::vector<char*> args;
  std::string name = train.string();
  args.push_back(name.data());
  for (int i = learn ? 1 : 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(name.c_str(), args.data());
  fmt::print(stderr,
             "ltsg: error: {}: cannot run {}: {} (training is the ltsg-train program, built "
             "with LibTorch: LTSG_WITH_TORCH=ON)\n",
             argv[1], name, std::strerror(errno));
  return static_cast<int>(ltsg::ExitCode::kRuntime);
}

int Run(int argc, char** argv) {
  namespace apps = ltsg::apps;
  if (argc >= 2 && (std::string(argv[1]) == "train" || std::string(argv[1]) == "learn"))
    return ExecTrain(argc, argv);
  CLI::App app{"ltsg: constraint-enforcing rendezvous and docking with the Time Shift Governor"};
  app.require_subcommand(1);
  std::vector<apps::Command> commands;
  auto add = [&](const char* name, const char* help, auto adder) {
    CLI::App* sub = app.add_subcommand(name, help);
    commands.push_back({sub, adder(*sub)});
  };
  add("simulate", "Fly one mission and write its summary and time histories",
      apps::AddSimulateCommand);
  add("gains", "Write the precomputed DTLQ gain schedule as CSV", apps::AddGainsCommand);
  add("campaign", "Fly a Monte Carlo campaign of dispersed runs (parallel, resumable, shardable)",
      apps::AddCampaignCommand);
  add("merge", "Join the shard directories of one campaign", apps::AddMergeCommand);
  add("rerun", "Re-fly one run of a campaign and check it bit for bit", apps::AddRerunCommand);
  add("dataset", "Generate a training dataset (HDF5) of TSG trajectories", apps::AddDatasetCommand);
  // Listed for --help only: "train" never reaches the parser (ExecTrain above).
  app.add_subcommand("train",
                     "Train the time-shift predictor on a dataset (runs ltsg-train, which links "
                     "LibTorch; grid search optional)");
  app.add_subcommand(
      "learn",
      "A model of the scenario in one command: dataset, one DAgger round, "
      "evaluation against the TSG, report, within --budget-minutes (runs ltsg-train)");
  add("report", "Figures and report.md of a campaign (--retain full) or a simulate comparison",
      apps::AddReportCommand);
  add("inspect", "Validate a dataset or a run record and print what it holds",
      apps::AddInspectCommand);
  add("keys", "List every scenario-file key with its type and default", apps::AddKeysCommand);
  add("export-governor",
      "Write the scenario's governor as one governor file for flight code (C API, docs/flight.md)",
      apps::AddExportGovernorCommand);
  return apps::RunProgram("ltsg", app, commands, argc, argv);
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
