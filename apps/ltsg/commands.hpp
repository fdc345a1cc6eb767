// SPDX-License-Identifier: MIT
// Subcommands of the ltsg program; each registers its options and returns a runner.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace ltsg::apps {

/// Runs a parsed subcommand and returns the process exit code.
using Runner = std::function<int()>;

Runner AddSimulateCommand(CLI::App& app);
Runner AddGainsCommand(CLI::App& app);
Runner AddKeysCommand(CLI::App& app);
Runner AddCampaignCommand(CLI::App& app);
Runner AddMergeCommand(CLI::App& app);
Runner AddRerunCommand(CLI::App& app);

/// The command line as typed, for manifests.
const std::string& CommandLine();

}  // namespace ltsg::apps
