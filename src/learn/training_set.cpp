// SPDX-License-Identifier: MIT
#include "ltsg/learn/training_set.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <stdexcept>

#include "ltsg/common/check.hpp"
#include "ltsg/common/random.hpp"

namespace ltsg::learn {

TrajectoryTable MakeTrajectoryTable(FeatureSet features,
                                    double period_s,
                                    double shift_sign,
                                    const std::vector<std::int64_t>& offset,
                                    const std::vector<std::uint8_t>& split,
                                    const std::vector<double>& time_s,
                                    const std::vector<State>& chief_eci,
                                    const std::vector<State>& deputy_eci,
                                    const std::vector<double>& t_back_s,
                                    const std::vector<double>& t_back_prev_s,
                                    double mu_km3_s2) {
  const std::size_t n = t_back_s.size();
  if (offset.size() != split.size() + 1 || time_s.size() != n || chief_eci.size() != n ||
      deputy_eci.size() != n || offset.back() != static_cast<std::int64_t>(n) ||
      (!t_back_prev_s.empty() && t_back_prev_s.size() != n))
    ::ltsg::internal::ThrowInvalidArgument("MakeTrajectoryTable: inconsistent array sizes");
  if (shift_sign != -1.0 && shift_sign != 1.0)
    ::ltsg::internal::ThrowInvalidArgument("MakeTrajectoryTable: shift_sign must be -1 or +1");
  if (features == FeatureSet::kOrbit && !(mu_km3_s2 > 0.0))
    ::ltsg::internal::ThrowInvalidArgument("MakeTrajectoryTable: orbit features need mu > 0");
  TrajectoryTable t;
  t.features = features;
  t.feature_count = FeatureCount(features);
  t.period_s = period_s;
  t.offset = offset;
  t.split = split;
  t.start.resize(split.size());
  std::iota(t.start.begin(), t.start.end(), std::uint64_t{0});
  t.t_back_s = t_back_s;
  t.time_s = time_s;
  t.chief_eci = chief_eci;
  t.deputy_eci = deputy_eci;
  t.x.resize(n * static_cast<std::size_t>(t.feature_count));
  t.t_back_prev_s = t_back_prev_s.empty() ? TsgShiftsInForce(offset, t_back_s, shift_sign, period_s)
                                          : t_back_prev_s;
  t.distance_km.resize(n);
  t.label_unit_s.resize(n);
  for (std::size_t tr = 0; tr < split.size(); ++tr) {
    for (std::int64_t j = offset[tr]; j < offset[tr + 1]; ++j) {
      const std::size_t s = static_cast<std::size_t>(j);
      t.distance_km[s] = (Position(deputy_eci[s]) - Position(chief_eci[s])).norm();
      t.label_unit_s[s] = ComputeFeatures(
          features, time_s[s], chief_eci[s], deputy_eci[s], t.t_back_prev_s[s], period_s,
          t.x.data() + s * static_cast<std::size_t>(t.feature_count), mu_km3_s2);
    }
  }
  return t;
}

std::vector<double> TsgShiftsInForce(const std::vector<std::int64_t>& offset,
                                     const std::vector<double>& t_back_s,
                                     double shift_sign,
                                     double period_s) {
  std::vector<double> prev(t_back_s.size());
  for (std::size_t tr = 0; tr + 1 < offset.size(); ++tr)
    for (std::int64_t j = offset[tr]; j < offset[tr + 1]; ++j) {
      const std::size_t s = static_cast<std::size_t>(j);
      prev[s] = j == offset[tr] ? shift_sign * period_s : t_back_s[s - 1];
    }
  return prev;
}

std::vector<int> TrajectoriesOfSplit(const TrajectoryTable& table, std::uint8_t split) {
  std::vector<int> out;
  for (std::size_t i = 0; i < table.split.size(); ++i)
    if (table.split[i] == split) out.push_back(static_cast<int>(i));
  return out;
}

std::vector<std::int64_t> PhaseWindows(const TrajectoryTable& table,
                                       const PhaseLayout& layout,
                                       int phase,
                                       const std::vector<int>& trajectories) {
  const int w = layout.phases.at(static_cast<std::size_t>(phase)).window;
  std::vector<std::int64_t> out;
  for (int tr : trajectories) {
    const std::int64_t begin = table.offset[static_cast<std::size_t>(tr)];
    const std::int64_t end = table.offset[static_cast<std::size_t>(tr) + 1];
    for (std::int64_t j = begin; j < end; ++j) {
      if (j - begin + 1 < w) continue;
      if (layout.Select(j == begin, table.distance_km[static_cast<std::size_t>(j)]) == phase)
        out.push_back(j);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> AssignFolds(const std::vector<int>& trajectories,
                             int folds,
                             std::uint64_t seed,
                             const std::vector<std::uint64_t>& start) {
  if (folds < 2) ::ltsg::internal::ThrowInvalidArgument("AssignFolds: folds must be >= 2");
  if (!start.empty()) {  // folds of the distinct starts, in order of first appearance
    std::vector<int> first;
    std::map<std::uint64_t, int> group;
    std::vector<int> of(trajectories.size());
    for (std::size_t i = 0; i < trajectories.size(); ++i) {
      const std::uint64_t key = start.at(static_cast<std::size_t>(trajectories[i]));
      const auto [it, added] = group.emplace(key, static_cast<int>(first.size()));
      if (added) first.push_back(static_cast<int>(first.size()));
      of[i] = it->second;
    }
    const std::vector<int> fold_of_group = AssignFolds(first, folds, seed);
    std::vector<int> fold(trajectories.size());
    for (std::size_t i = 0; i < trajectories.size(); ++i)
      fold[i] = fold_of_group[static_cast<std::size_t>(of[i])];
    return fold;
  }
  std::vector<std::size_t> perm(trajectories.size());
  std::iota(perm.begin(), perm.end(), std::size_t{0});
  Random rng(seed, 0x6b666f6c64ULL);  // "kfold"
  for (std::size_t i = perm.size(); i > 1; --i)
    std::swap(perm[i - 1], perm[static_cast<std::size_t>(rng.NextU64() % i)]);
  std::vector<int> fold(trajectories.size());
  for (std::size_t r = 0; r < perm.size(); ++r)
    fold[perm[r]] = static_cast<int>(r % static_cast<std::size_t>(folds));
  return fold;
}

}  // namespace ltsg::learn
