// SPDX-License-Identifier: MIT
// The grid search's record files (<out>.work/grid/<phase>-<config>.json, docs/learning.md).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ltsg/learn/predictor_model.hpp"

namespace ltsg::io {

/// One configuration of a grid search, cross-validated (<out>.work/grid/<phase>-<config>.json):
/// the search it belongs to (`setup` and `window`), its hyperparameters and its losses.
struct GridRecord {
  std::string phase;  ///< "initial", "far", "near"
  int window = 0;
  std::string setup;  ///< what every record of one search shares (TrainingSetup::GridKey)
  std::size_t config = 0;
  learn::HyperParams hyper;
  int folds = 0;
  double mean_validation_loss = 0.0;
  std::vector<double> fold_validation_loss;
  std::vector<int> fold_best_epoch;
};

/// The record file's text.
std::string GridRecordJson(const GridRecord& record);

/// Reads a record and checks that it belongs to this search: the same setup and window and the
/// hyperparameters of configuration `config` of the grid; InputError naming the file and what
/// differs otherwise (`grid_path` and `work_grid_dir` are named in the advice).
GridRecord ReadGridRecord(const std::string& path,
                          const std::string& setup,
                          int window,
                          const learn::HyperParams& hyper,
                          std::size_t config,
                          const std::string& grid_path,
                          const std::string& work_grid_dir);

}  // namespace ltsg::io
