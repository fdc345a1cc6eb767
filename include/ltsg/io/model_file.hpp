// SPDX-License-Identifier: MIT
// The model directory (docs/learning.md): model.json plus one HDF5 weights file per phase model.
// Loading validates everything (schema, architecture, every parameter shape, normalization,
// file checksums, the scenario and its PA-SW layout) before the first forward pass.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "ltsg/io/scenario_config.hpp"
#include "ltsg/learn/predictor_model.hpp"

namespace ltsg::io {

/// Writes `model` to directory `dir` atomically: a temporary directory renamed over `dir`.
/// `extra_files` (name, content) are written beside model.json (training report, history).
void WriteModel(const learn::PredictorModel& model, const std::string& dir,
                const std::vector<std::pair<std::string, std::string>>& extra_files = {});

/// Reads and validates a model directory. With a scenario, also checks that the model was
/// trained for it (hash) and has exactly its phase models (kinds, windows, near distance).
/// Throws InputError with ExitCode::kModel naming the file and the field.
learn::PredictorModel ReadModel(const std::string& dir, const Scenario* scenario = nullptr);

/// The directory --governor ltsg uses for `scenario` without --models: learning.models_dir,
/// or models/<scenario.name> beside the scenario file's directory; relative paths are taken
/// from the scenario file's directory.
std::string DefaultModelDir(const Scenario& scenario);

}  // namespace ltsg::io
