// SPDX-License-Identifier: MIT
// Feature rows of a dataset's trajectories and the windows of each phase model: the inputs of
// training and evaluation. Windows use the trajectory's own past samples only (SPEC §6).
#pragma once

#include <cstdint>
#include <vector>

#include "ltsg/common/types.hpp"
#include "ltsg/learn/features.hpp"

namespace ltsg::learn {

/// Samples of many trajectories, grouped by trajectory (dim: samples x F for x).
struct TrajectoryTable {
  FeatureSet features = FeatureSet::kPhysics;
  int feature_count = 0;
  double period_s = 0.0;
  std::vector<std::int64_t> offset;  ///< trajectories + 1
  std::vector<std::uint8_t> split;   ///< per trajectory: 0 train, 1 validation, 2 test
  /// Per trajectory: the start it was flown from. A union of datasets holds several
  /// trajectories of one start (TSG and relabelled flights); they share a split and a fold.
  std::vector<std::uint64_t> start;
  std::vector<double> x;              ///< feature rows, samples x F
  std::vector<double> t_back_s;       ///< labels
  std::vector<double> t_back_prev_s;  ///< shift in force before each update (+-period first)
  std::vector<double> label_unit_s;   ///< per sample: LabelUnit (the period for kOrbit, else 1)
  std::vector<double> time_s, distance_km;
  std::vector<State> chief_eci, deputy_eci;
  std::size_t trajectories() const { return split.size(); }
  std::size_t samples() const { return t_back_s.size(); }
  /// label_unit_s[s], or 1 s for a table built without it.
  double LabelUnitAt(std::size_t s) const { return label_unit_s.empty() ? 1.0 : label_unit_s[s]; }
};

/// Builds the table; `offset` has trajectories + 1 entries over the per-sample vectors.
/// `shift_sign` is the approach side's (governor::ClosedLoopModel::shift_sign): -1 or +1.
/// `t_back_prev_s`: the shift in force before each sample (stored in relabelled datasets);
/// empty: TsgShiftsInForce. `start` is set to the trajectory's position. `mu_km3_s2`: the central
/// body's, used by FeatureSet::kOrbit only (its features and label unit come from each state).
TrajectoryTable MakeTrajectoryTable(FeatureSet features,
                                    double period_s,
                                    double shift_sign,
                                    const std::vector<std::int64_t>& offset,
                                    const std::vector<std::uint8_t>& split,
                                    const std::vector<double>& time_s,
                                    const std::vector<State>& chief_eci,
                                    const std::vector<State>& deputy_eci,
                                    const std::vector<double>& t_back_s,
                                    const std::vector<double>& t_back_prev_s = {},
                                    double mu_km3_s2 = 0.0);

/// The shift in force before each sample of TSG trajectories: the previous sample's label, and
/// `shift_sign * period_s` at each trajectory's first (no shift is in force yet, SPEC §6).
std::vector<double> TsgShiftsInForce(const std::vector<std::int64_t>& offset,
                                     const std::vector<double>& t_back_s,
                                     double shift_sign,
                                     double period_s);

/// Trajectory indices whose split is `split`, ascending.
std::vector<int> TrajectoriesOfSplit(const TrajectoryTable& table, std::uint8_t split);

/// End samples j of the windows of phase `phase` in the given trajectories: the layout selects
/// that phase at j and the window [j - w + 1, j] lies inside j's trajectory. Ascending.
std::vector<std::int64_t> PhaseWindows(const TrajectoryTable& table,
                                       const PhaseLayout& layout,
                                       int phase,
                                       const std::vector<int>& trajectories);

/// Splits `trajectories` into `folds` groups by a permutation seeded by `seed`; returns fold
/// membership (same order as the input). Grouped by trajectory: no trajectory in two folds, and
/// with `start` (per trajectory of the table, TrajectoryTable::start) no start in two folds.
std::vector<int> AssignFolds(const std::vector<int>& trajectories,
                             int folds,
                             std::uint64_t seed,
                             const std::vector<std::uint64_t>& start = {});

}  // namespace ltsg::learn
