// SPDX-License-Identifier: MIT
// The training table of one or more datasets (docs/learning.md, "Learning from its own flights"):
// TSG datasets and relabelled ones (DAgger) trained on as one, each start in one split.
#pragma once

#include <vector>

#include "ltsg/config/scenario.hpp"
#include "ltsg/io/dataset.hpp"
#include "ltsg/learn/training_set.hpp"

namespace ltsg::run {

/// The datasets' trajectories as one table, in order, each with the shift in force of its own
/// flight (stored, or learn::TsgShiftsInForce). Trajectories flown from one start (dataset seed and
/// trajectory index) share TrajectoryTable::start, and must share a split: throws InputError (exit
/// 4) naming both files otherwise, so that no start is trained on in one file and tested on in
/// another. `shift_sign`: the approach side's, -1 or +1. A start is a (scenario hash, seed, index):
/// the datasets of a family fly one seed's indices on many orbits. FeatureSet::kOrbit takes
/// datasets of different Chief periods (a family's orbits), with the central body's `mu_km3_s2`.
learn::TrajectoryTable TrainingTable(const std::vector<io::Dataset>& datasets,
                                     learn::FeatureSet features,
                                     double shift_sign,
                                     double mu_km3_s2 = 0.0);

/// Checks that a dataset was flown with this scenario: its scenario hash, and the attributes
/// outside its content hash that a model depends on (the Chief period and P_TSG, against the
/// scenario's own) and the side of its labels. Throws InputError (exit 4) naming the attribute.
void CheckDatasetMatchesScenario(const io::Dataset& d, const config::Scenario& sc);

}  // namespace ltsg::run
