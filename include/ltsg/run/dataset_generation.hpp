// SPDX-License-Identifier: MIT
// Generating training datasets (SPEC §6): trajectories flown under the bisection TSG from
// dispersed starts, or flown by a learned governor and relabelled by the TSG (DAgger,
// docs/learning.md), in parallel, shardable, resumable and bit-reproducible like a campaign. The
// file format is ltsg/io/dataset.hpp.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "ltsg/config/scenario.hpp"
#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/io/dataset.hpp"
#include "ltsg/learn/predictor_model.hpp"
#include "ltsg/run/worker_pool.hpp"

namespace ltsg::run {

struct DatasetOptions {
  int trajectories = 500;
  int jobs = 0;
  std::uint64_t seed = 1;
  int shard_index = 0;
  int shard_count = 1;
  std::string out_path;  ///< data.h5; parts go to <out_path>.parts/
  bool resume = false;
  bool keep_parts = false;
  bool assemble = true;  ///< assemble when every part exists (false: leave it to a coordinator)
  std::string command;
  /// Relabelling (schema 2): the model directory whose L-TSG flies; "" = TSG trajectories.
  std::string relabel_models;
  int round = 1;  ///< DAgger round recorded with a relabelled dataset (>= 1)
};

/// Flies trajectory `index` of `seed` under the TSG and returns its samples.
io::TrajectorySamples SampleTrajectory(const config::Scenario& scenario,
                                       const governor::ClosedLoopModel& model,
                                       const governor::TerminalCertificate* certificate,
                                       std::uint64_t seed,
                                       std::uint64_t index);

/// Flies trajectory `index` of `seed` (the start SampleTrajectory flies) with the L-TSG of
/// `predictor`, and labels every sample with the TSG's answer from that state and shift in force
/// (governor::ExpertShadow): the shift the TSG would command, also where it verifies nothing
/// one horizon ahead (then it keeps the shift in force, as in its own flights).
io::TrajectorySamples RelabelTrajectory(const config::Scenario& scenario,
                                        const governor::ClosedLoopModel& model,
                                        const governor::TerminalCertificate* certificate,
                                        const learn::PredictorModel& predictor,
                                        std::uint64_t seed,
                                        std::uint64_t index);

/// What a relabelled dataset records about the governor that flew it.
io::RelabelProvenance RelabelProvenanceOf(const config::Scenario& scenario,
                                          const std::string& models_dir,
                                          int round);

/// Generates (or resumes) this shard's parts, then assembles the file if every part exists.
io::DatasetResult GenerateDataset(const config::Scenario& scenario,
                                  const DatasetOptions& options,
                                  const std::function<void(const Progress&)>& progress = {},
                                  const std::atomic<bool>* cancel = nullptr);

}  // namespace ltsg::run
