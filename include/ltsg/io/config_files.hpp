// SPDX-License-Identifier: MIT
// The input files a user writes: scenarios, training configurations and hyperparameter grids
// (their keys and checks are the config module's). Every problem is an InputError naming the
// file, the key and the reason.
#pragma once

#include <string>
#include <vector>

#include "ltsg/config/family.hpp"
#include "ltsg/config/scenario.hpp"
#include "ltsg/config/train_config.hpp"

namespace ltsg::io {

/// Reads and validates a scenario file, then applies `overrides` (config::ParseScenario).
config::Scenario LoadScenario(const std::string& path,
                              const std::vector<std::string>& overrides = {});

/// Reads a family file and its base scenario (family.scenario, relative to the family file's
/// directory; config::ParseFamily).
config::Family LoadFamily(const std::string& path);

/// True when `path` is a TOML file with a [family] table (a family, not a scenario).
bool IsFamilyFile(const std::string& path);

/// Reads a training configuration (config::ParseTrainConfig).
config::TrainConfig LoadTrainConfig(const std::string& path);

/// Reads a hyperparameter grid (config::ParseHyperGrid).
config::HyperGrid LoadHyperGrid(const std::string& path);

}  // namespace ltsg::io
