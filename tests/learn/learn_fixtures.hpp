// SPDX-License-Identifier: MIT
// Small real datasets for the learning tests: a few LEO trajectories flown under the TSG.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <random>

#include "ltsg/io/dataset.hpp"
#include "ltsg/learn/eigen_net.hpp"
#include "ltsg/learn/training_set.hpp"
#include "ltsg/run/dataset_generation.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::testing {

/// `n` dispersed LEO trajectories of seed 7 as a dataset (split 60/20/20), built once per n and
/// kept in the temporary directory (validated on read), so that the test processes share it.
inline const io::Dataset& SmallLeoDataset(int n = 10) {
  static std::map<int, io::Dataset> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  const config::Scenario& sc = ShippedScenario("leo");
  const std::string path =
      (std::filesystem::temp_directory_path() /
       ("ltsg_test_leo_" + std::to_string(n) + "_" + sc.hash.substr(0, 16) + ".h5"))
          .string();
  try {
    if (std::filesystem::exists(path)) return cache.emplace(n, io::ReadDataset(path)).first->second;
  } catch (const std::exception&) {
    // a damaged cache file: rebuild it below
  }
  io::Dataset d;
  d.scenario_name = sc.name;
  d.scenario_hash = sc.hash;
  d.seed = 7;
  d.period_s = ShippedModel("leo").period_s();
  d.p_tsg_s = sc.update_period_s;
  d.split = io::SplitTrajectories(static_cast<std::size_t>(n), 7);
  d.offset.push_back(0);
  for (int k = 0; k < n; ++k) {
    const io::TrajectorySamples s = run::SampleTrajectory(
        sc, ShippedModel("leo"), &ShippedCertificate("leo"), 7, static_cast<std::uint64_t>(k));
    d.trajectory_index.push_back(static_cast<std::uint64_t>(k));
    d.success.push_back(s.success ? 1 : 0);
    d.initial_deputy_eci.push_back(s.initial_deputy_eci);
    for (std::size_t j = 0; j < s.time_s.size(); ++j) {
      d.time_s.push_back(s.time_s[j]);
      d.chief_eci.push_back(s.chief_eci[j]);
      d.deputy_eci.push_back(s.deputy_eci[j]);
      d.t_back_s.push_back(s.t_back_s[j]);
    }
    d.offset.push_back(static_cast<std::int64_t>(d.time_s.size()));
  }
  for (std::size_t i = 0; i < d.time_s.size(); ++i) {
    d.distance_km.push_back((Position(d.deputy_eci[i]) - Position(d.chief_eci[i])).norm());
    d.phase_s.push_back(std::fmod(d.time_s[i], d.period_s));
  }
  d.content_sha256 = io::DatasetContentSha256(d);
  WriteDataset(d, path);      // atomic: parallel test processes may race
  d = io::ReadDataset(path);  // fills content_sha256 and validates
  return cache.emplace(n, std::move(d)).first->second;
}

inline learn::TrajectoryTable SmallLeoTable(learn::FeatureSet f, int n = 10) {
  const io::Dataset& d = SmallLeoDataset(n);
  return learn::MakeTrajectoryTable(f, d.period_s, -1.0, d.offset, d.split, d.time_s, d.chief_eci,
                                    d.deputy_eci, d.t_back_s);
}

/// Matrices of values uniform in [-scale, scale], drawn in order from one seeded generator.
class RandomFill {
 public:
  RandomFill(unsigned seed, double scale) : g_(seed), u_(-scale, scale) {}
  Eigen::MatrixXd operator()(Eigen::Index rows, Eigen::Index cols) {
    Eigen::MatrixXd m(rows, cols);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = u_(g_);
    return m;
  }

 private:
  std::mt19937_64 g_;
  std::uniform_real_distribution<double> u_;
};

/// Random weights of the right shapes (uniform in [-scale, scale]; BatchNorm variances `var`).
inline learn::NetWeights RandomNetWeights(
    int features, int hidden, unsigned seed, double scale, double var, double fc_bias = 0.0) {
  RandomFill fill(seed, scale);
  learn::NetWeights w;
  w.features = features;
  w.hidden = hidden;
  w.bn_weight = fill(features, 1);
  w.bn_bias = fill(features, 1);
  w.bn_running_mean = fill(features, 1);
  w.bn_running_var = Eigen::VectorXd::Constant(features, var);
  w.weight_ih = fill(4 * hidden, features);
  w.weight_hh = fill(4 * hidden, hidden);
  w.bias_ih = fill(4 * hidden, 1);
  w.bias_hh = fill(4 * hidden, 1);
  w.fc_weight = fill(1, hidden);
  w.fc_bias = fc_bias;
  return w;
}

/// Random weights of the feed-forward ablation network over `window` samples.
inline learn::NetWeights RandomMlpWeights(int features,
                                          int hidden,
                                          int window,
                                          unsigned seed,
                                          double scale,
                                          double var,
                                          double fc_bias = 0.0) {
  learn::NetWeights w = RandomNetWeights(features, hidden, seed, scale, var, fc_bias);
  RandomFill fill(seed + 1000, scale);
  w.architecture = learn::Architecture::kMlp;
  w.window = window;
  w.weight_ih.resize(0, 0);
  w.weight_hh.resize(0, 0);
  w.bias_ih.resize(0);
  w.bias_hh.resize(0);
  w.l1_weight = fill(hidden, static_cast<Eigen::Index>(window) * features);
  w.l1_bias = fill(hidden, 1);
  w.l2_weight = fill(hidden, hidden);
  w.l2_bias = fill(hidden, 1);
  return w;
}

}  // namespace ltsg::testing
