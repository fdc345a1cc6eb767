// SPDX-License-Identifier: MIT
#include "ltsg/run/training_data.hpp"

#include <fmt/format.h>

#include <map>
#include <string>
#include <tuple>
#include <utility>

#include "ltsg/astro/kepler.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/constraints/constraint_set.hpp"

namespace ltsg::run {

learn::TrajectoryTable TrainingTable(const std::vector<io::Dataset>& datasets,
                                     learn::FeatureSet features,
                                     double shift_sign,
                                     double mu_km3_s2) {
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
  std::map<std::tuple<std::string, std::uint64_t, std::uint64_t>, Seen> starts;
  for (const io::Dataset& d : datasets) {
    if (features != learn::FeatureSet::kOrbit && d.period_s != datasets.front().period_s)
      throw InputError(d.path, "attribute period_s",
                       fmt::format("= {} s, but {} has {} s: datasets of one scenario only",
                                   d.period_s, datasets.front().path, datasets.front().period_s));
    const std::vector<double> in_force =
        d.relabel ? d.t_back_prev_s
                  : learn::TsgShiftsInForce(d.offset, d.t_back_s, shift_sign, d.period_s);
    for (std::size_t t = 0; t < d.trajectories(); ++t) {
      const auto key = std::make_tuple(d.scenario_hash, d.seed, d.trajectory_index[t]);
      const auto [it, added] =
          starts.emplace(key, Seen{d.split[t], static_cast<std::uint64_t>(starts.size()), &d.path});
      if (!added && it->second.split != d.split[t])
        throw InputError(
            d.path, "/trajectories/split",
            fmt::format("trajectory {} of seed {} is in split {} here and {} in {}: the union "
                        "would train on a start it tests on. Relabel with the same --seed and "
                        "--trajectories as the TSG dataset",
                        std::get<2>(key), std::get<1>(key), d.split[t], it->second.split,
                        *it->second.file),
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
                                 time, chief, deputy, t_back, prev, mu_km3_s2);
  table.start = std::move(start);
  return table;
}

namespace {

[[noreturn]] void BadDataset(const std::string& file,
                             const std::string& field,
                             const std::string& why) {
  throw InputError(file, field, why, ExitCode::kDataset);
}

}  // namespace

void CheckDatasetMatchesScenario(const io::Dataset& d, const config::Scenario& sc) {
  if (d.scenario_hash != sc.hash)
    BadDataset(d.path, "attribute scenario_hash",
               fmt::format("dataset flown with scenario \"{}\" ({}), not {} ({})", d.scenario_name,
                           d.scenario_hash.substr(0, 12), sc.source, sc.hash.substr(0, 12)));
  const double period = astro::KeplerOrbit(sc.chief, sc.closed_loop.mu_km3_s2).period_s();
  if (!(std::abs(d.period_s - period) <= 1e-9 * period))
    BadDataset(d.path, "attribute period_s",
               fmt::format("= {} s, but the scenario's Chief period is {} s: the file was edited",
                           d.period_s, period));
  if (d.p_tsg_s != sc.update_period_s)
    BadDataset(
        d.path, "attribute p_tsg_s",
        fmt::format(
            "= {} s, but the scenario's governor.update_period_s is {} s: the file was edited",
            d.p_tsg_s, sc.update_period_s));
  const double sign = constraints::SideSign(sc.closed_loop.constraints.approach);
  for (std::size_t i = 0; i < d.t_back_s.size(); ++i) {
    if (sign * d.t_back_s[i] < 0.0)
      BadDataset(d.path, "/samples/t_back_s",
                 fmt::format(
                     "row {}: label {} is on the other side of 0 than the scenario's approach "
                     "({})",
                     i, d.t_back_s[i], constraints::ToString(sc.closed_loop.constraints.approach)));
    if (d.relabel && sign * d.t_back_prev_s[i] < 0.0)
      BadDataset(
          d.path, "/samples/t_back_prev_s",
          fmt::format("row {}: shift {} is on the other side of 0 than the scenario's approach "
                      "({})",
                      i, d.t_back_prev_s[i],
                      constraints::ToString(sc.closed_loop.constraints.approach)));
  }
}

}  // namespace ltsg::run
