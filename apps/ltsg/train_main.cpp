// SPDX-License-Identifier: MIT
// ltsg-train: `ltsg train` as a program of its own, the only one that links LibTorch, so that
// every other subcommand starts without loading it (README, "Programs").
#include <CLI/CLI.hpp>
#include <cstdio>
#include <vector>

#include "commands.hpp"
#include "ltsg/common/errors.hpp"

int main(int argc, char** argv) {
  try {
    CLI::App app{"ltsg train: the time-shift predictor from a dataset (docs/learning.md)",
                 "ltsg train"};
    const std::vector<ltsg::apps::Command> commands = {{&app, ltsg::apps::AddTrainCommand(app)}};
    return ltsg::apps::RunProgram("ltsg-train", app, commands, argc, argv);
  } catch (...) {  // nothing may escape main: report and exit with the runtime code
    std::fputs("ltsg: internal error: unexpected exception\n", stderr);
    return static_cast<int>(ltsg::ExitCode::kRuntime);
  }
}
