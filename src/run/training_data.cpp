// SPDX-License-Identifier: MIT
#include "ltsg/run/training_data.hpp"

#include <fmt/format.h>

#include <map>
#include <string>
#include <utility>

#include "ltsg/common/errors.hpp"

namespace ltsg::run {

learn::TrajectoryTable TrainingTable(const std::vector<io::Dataset>& datasets,
                                     learn::FeatureSet features,
                                     double shift_sign) {
  if (datasets.empty()) throw InputError("--data", "", "at least one dataset is required");
  std::vector<std::int64_t> offset = {0};
  std::vector<std::uint8_t> split;
  std::vector<std::uint64_t> start;
  std::vector<double> time, t_back, prev;
  std::vector<State> chief, deputy;
  struct Seen {
    std::uint8_t split;
    std::uint64_t id;
    const std::string* file;
  };
  std::map<std::pair<std::uint64_t, std::uint64_t>, Seen> starts;
  for (const io::Dataset& d : datasets) {
    if (d.period_s != datasets.front().period_s)
      throw InputError(d.path, "attribute period_s",
                       fmt::format("= {} s, but {} has {} s: datasets of one scenario only",
                                   d.period_s, datasets.front().path, datasets.front().period_s));
    const std::vector<double> in_force =
        d.relabel ? d.t_back_prev_s
                  : learn::TsgShiftsInForce(d.offset, d.t_back_s, shift_sign, d.period_s);
    for (std::size_t t = 0; t < d.trajectories(); ++t) {
      const auto key = std::make_pair(d.seed, d.trajectory_index[t]);
      const auto [it, added] =
          starts.emplace(key, Seen{d.split[t], static_cast<std::uint64_t>(starts.size()), &d.path});
      if (!added && it->second.split != d.split[t])
        throw InputError(
            d.path, "/trajectories/split",
            fmt::format("trajectory {} of seed {} is in split {} here and {} in {}: the union "
                        "would train on a start it tests on. Relabel with the same --seed and "
                        "--trajectories as the TSG dataset",
                        key.second, key.first, d.split[t], it->second.split, *it->second.file),
            ExitCode::kDataset);
      split.push_back(d.split[t]);
      start.push_back(it->second.id);
      const std::size_t b = static_cast<std::size_t>(d.offset[t]);
      const std::size_t e = static_cast<std::size_t>(d.offset[t + 1]);
      time.insert(time.end(), d.time_s.begin() + b, d.time_s.begin() + e);
      t_back.insert(t_back.end(), d.t_back_s.begin() + b, d.t_back_s.begin() + e);
      prev.insert(prev.end(), in_force.begin() + b, in_force.begin() + e);
      chief.insert(chief.end(), d.chief_eci.begin() + b, d.chief_eci.begin() + e);
      deputy.insert(deputy.end(), d.deputy_eci.begin() + b, d.deputy_eci.begin() + e);
      offset.push_back(static_cast<std::int64_t>(time.size()));
    }
  }
  learn::TrajectoryTable table =
      learn::MakeTrajectoryTable(features, datasets.front().period_s, shift_sign, offset, split,
                                 time, chief, deputy, t_back, prev);
  table.start = std::move(start);
  return table;
}

}  // namespace ltsg::run
