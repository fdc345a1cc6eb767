// SPDX-License-Identifier: MIT
// Training datasets for the learned governor (SPEC §6): trajectories flown under the bisection
// TSG from dispersed starts, one sample per TSG update, in an HDF5 file with a validated schema
// (docs/dataset.md), and the parts directory they are assembled from. Schema 2 holds relabelled
// trajectories (DAgger, docs/learning.md): flown by a learned governor, labelled by the TSG.
// Flying them is ltsg/run/dataset_generation.hpp.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ltsg/common/types.hpp"
#include "ltsg/config/scenario.hpp"

namespace ltsg::io {

/// Schema 1: TSG trajectories. Schema 2: relabelled trajectories (t_back_prev_s, provenance).
inline constexpr int kDatasetSchemaVersion = 1;
inline constexpr int kRelabelledSchemaVersion = 2;

/// Who flew a relabelled dataset (schema 2): the learned governor whose states were labelled.
struct RelabelProvenance {
  std::string model_name;    ///< the model directory's name
  std::string model_sha256;  ///< SHA-256 of its model.json (which holds every weight file's)
  std::string rule;          ///< the hybrid rule flown: "n1=10 n2=3 eps_s=1e-10 extrapolate=0"
  int round = 1;             ///< DAgger round (1: flown by a model trained on TSG data only)
  bool operator==(const RelabelProvenance&) const = default;
};

/// Trajectory-level split (SPEC §6): never by sample.
enum class Split : std::uint8_t { kTrain = 0, kValidation = 1, kTest = 2 };

/// One trajectory's samples: at t = 0 and at every TSG update until t_back first reaches 0.
struct TrajectorySamples {
  std::uint64_t index = 0;
  bool success = false;
  State initial_deputy_eci = State::Zero();
  std::vector<double> time_s;
  std::vector<State> chief_eci;
  std::vector<State> deputy_eci;
  std::vector<double> t_back_s;  ///< the label: the shift the TSG chose at that update
  /// Relabelled trajectories only: the shift in force before each update (the flown governor's;
  /// sign * period at t = 0). Empty for TSG trajectories, where it is the previous label.
  std::vector<double> t_back_prev_s;
};

/// A dataset in memory (what the HDF5 file holds).
struct Dataset {
  std::string path;
  int schema_version = kDatasetSchemaVersion;
  std::string scenario_name;
  std::string scenario_hash;
  std::uint64_t seed = 0;
  double p_tsg_s = 0.0;
  double period_s = 0.0;
  std::vector<std::uint64_t> trajectory_index;  ///< per trajectory
  std::vector<std::uint8_t> split;              ///< per trajectory: Split
  std::vector<std::uint8_t> success;            ///< per trajectory
  std::vector<State> initial_deputy_eci;        ///< per trajectory
  std::vector<std::int64_t>
      offset;  ///< trajectories + 1; samples of t are [offset[t], offset[t+1])
  std::vector<double> time_s, t_back_s, distance_km, phase_s;  ///< per sample
  std::vector<State> chief_eci, deputy_eci;                    ///< per sample
  /// Schema 2 only: per sample, the shift in force before the update (empty in schema 1).
  std::vector<double> t_back_prev_s;
  std::optional<RelabelProvenance> relabel;  ///< schema 2 only
  std::string content_sha256;                ///< over every array (and provenance), in file order
  std::size_t samples() const { return time_s.size(); }
  std::size_t trajectories() const { return trajectory_index.size(); }
};

struct DatasetResult {
  bool assembled = false;         ///< every part existed and the HDF5 file was written
  bool already_complete = false;  ///< --resume found the same finished file: nothing was done
  bool interrupted = false;
  int parts_done = 0;  ///< parts of this shard present
  int parts_total = 0;
  int parts_present = 0;  ///< parts of all shards present
  std::string path;
};

/// Returns the split of each of `n` trajectories: 60/20/20, a permutation seeded by `seed`.
std::vector<std::uint8_t> SplitTrajectories(std::size_t n, std::uint64_t seed);

/// Assembles `<path>.parts/` into the HDF5 file (atomically) under an exclusive lock file, so
/// that of several shards finishing together exactly one assembles. Returns assembled = false
/// while parts are missing or another process holds the lock; throws InputError when a previous
/// assembly died holding it (remove `<path>.parts/assemble.lock`).
DatasetResult AssembleDataset(const std::string& path, bool keep_parts = false);

/// The parts directory of a dataset being generated: `<out_path>.parts/` holds manifest.json,
/// config.resolved.toml and one traj_<K>.bin per trajectory (native doubles).
std::string DatasetPartPath(const std::string& out_path, std::uint64_t index);
/// Writes one trajectory's part atomically.
void WriteDatasetPart(const std::string& out_path, const TrajectorySamples& samples);

/// The bytes of a part file (EncodePart's: a header, the samples, then the SHA-256 of both as a
/// trailer) decoded, for trajectory `index`. Throws InputError (exit 4) naming `source` on a bad
/// header, a truncation, a trailer that does not match (a damaged part) or another index.
TrajectorySamples ParseDatasetPart(std::string bytes,
                                   const std::string& source,
                                   std::uint64_t index);
/// Creates the parts directory of (scenario, seed, trajectories, relabel provenance), or checks
/// that the one there is the same dataset's. Throws InputError when it belongs to another
/// dataset, or when it holds parts of an interrupted single-process run and `resume` is false.
void OpenDatasetParts(const config::Scenario& scenario,
                      const std::string& out_path,
                      std::uint64_t seed,
                      int trajectories,
                      bool resume,
                      int shard_count,
                      const std::optional<RelabelProvenance>& relabel = std::nullopt);

/// SHA-256 over every array of the dataset, in file order (the content_sha256 attribute).
std::string DatasetContentSha256(const Dataset& dataset);

/// Writes a dataset to `path` atomically (temporary file + rename).
void WriteDataset(const Dataset& dataset, const std::string& path);

/// Reads and validates a dataset: schema version, attributes, array shapes and types, offsets,
/// split values, finite values, labels within a period of 0 on one side, non-empty. Throws
/// InputError with ExitCode::kDataset naming the file and the field.
Dataset ReadDataset(const std::string& path);

}  // namespace ltsg::io
