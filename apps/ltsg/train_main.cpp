// SPDX-License-Identifier: MIT
// ltsg-train: `ltsg train` and `ltsg learn` as a program of their own, the only one that links
// LibTorch, so that every other subcommand starts without loading it (README, "Programs").
// `ltsg-train learn ARGS` is `ltsg learn ARGS`; anything else is `ltsg train ARGS`.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ltsg/common/errors.hpp"

int main(int argc, char** argv) {
  try {
    if (argc >= 2 && std::string(argv[1]) == "learn") {
      CLI::App app{
          "ltsg learn: a model of a scenario in one command: TSG dataset, one DAgger "
          "round, evaluation against the TSG, report (docs/learning.md)",
          "ltsg learn"};
      const std::vector<ltsg::apps::Command> commands = {{&app, ltsg::apps::AddLearnCommand(app)}};
      static char name[] = "ltsg learn";  // the command line recorded and printed
      argv[1] = name;                     // parse the arguments after "learn"
      return ltsg::apps::RunProgram("ltsg-train", app, commands, argc - 1, argv + 1);
    }
    CLI::App app{"ltsg train: the time-shift predictor from a dataset (docs/learning.md)",
                 "ltsg train"};
    const std::vector<ltsg::apps::Command> commands = {{&app, ltsg::apps::AddTrainCommand(app)}};
    return ltsg::apps::RunProgram("ltsg-train", app, commands, argc, argv);
  } catch (...) {  // nothing may escape main: report and exit with the runtime code
    std::fputs("ltsg: internal error: unexpected exception\n", stderr);
    return static_cast<int>(ltsg::ExitCode::kRuntime);
  }
}
