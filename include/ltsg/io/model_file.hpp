// SPDX-License-Identifier: MIT
// The model directory (docs/learning.md): model.json plus one HDF5 weights file per phase model.
// Loading validates everything (schema, architecture, every parameter shape, normalization,
// file checksums, the scenario and its PA-SW layout) before the first forward pass.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ltsg/config/scenario.hpp"
#include "ltsg/learn/predictor_model.hpp"

namespace ltsg::io {

/// Writes `model` to directory `dir` atomically: a temporary directory renamed over `dir`.
/// `extra_files` (name, content) are written beside model.json (training report, history).
void WriteModel(const learn::PredictorModel& model,
                const std::string& dir,
                const std::vector<std::pair<std::string, std::string>>& extra_files = {});

/// Reads and validates a model directory. With a scenario, also checks that the model was
/// trained for it (hash) and has exactly its phase models (kinds, windows, near distance).
/// Throws InputError with ExitCode::kModel naming the file and the field.
learn::PredictorModel ReadModel(const std::string& dir, const config::Scenario* scenario = nullptr);

/// Parses and validates model.json text alone (no weights are read; each phase's weights hold
/// only features and hidden). `source` names it in errors; the weights' SHA-256 values are
/// appended to *weights_sha256 when non-null. What ReadModel runs first; the fuzz target.
learn::PredictorModel ParseModelManifest(std::string_view text,
                                         const std::string& source,
                                         std::vector<std::string>* weights_sha256 = nullptr);

}  // namespace ltsg::io
