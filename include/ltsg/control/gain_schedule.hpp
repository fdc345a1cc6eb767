// SPDX-License-Identifier: MIT
// Periodic DTLQ gain table over one Chief period (paper eqs. 5-6, SPEC §3), indexed like the
// Chief ephemeris so that one table lookup serves both.
#pragma once

#include <vector>

#include "ltsg/astro/ephemeris.hpp"
#include "ltsg/common/types.hpp"
#include "ltsg/control/dare.hpp"

namespace ltsg::control {

struct GainScheduleOptions {
  /// Control (hold) period of the discretization, s. > 0. SPEC §2: 1 s.
  double dt_s = 1.0;
  /// Diagonal of Q (km^-2 for positions, (km/s)^-2 for velocities). SPEC §3: (10,10,10,1,1,1).
  Eigen::Matrix<double, 6, 1> q_diag =
      (Eigen::Matrix<double, 6, 1>() << 10, 10, 10, 1, 1, 1).finished();
  /// Diagonal of R ((km/s^2)^-2). SPEC §3: (1,1,1).
  Vector3 r_diag = Vector3::Ones();
  DareOptions dare;
  /// Throws std::invalid_argument naming the field when a value is out of range.
  void Validate() const;
};

/// Aggregate report of the table computation.
struct GainScheduleSummary {
  int nodes = 0;
  double max_relative_residual = 0.0;
  double max_spectral_radius = 0.0;
  int max_iterations = 0;
  double time_s = 0.0;
};

/// K at every node of the Chief ephemeris, linear interpolation in between.
/// Immutable after construction; share one instance between threads.
class GainSchedule {
 public:
  /// Linearizes at each ephemeris node, discretizes over dt_s and solves the frozen-time DARE.
  /// Throws std::runtime_error naming the node when a DARE does not converge or the closed loop
  /// is not stable (spectral radius >= 1). Cost: one 6x6 DARE per node.
  GainSchedule(const astro::ChiefEphemeris& ephemeris, const GainScheduleOptions& options);

  /// Rebuilds a table from NodeValues() of one (docs/flight.md): `n` intervals of `step_s`,
  /// (n + 1) x 18 values (each K row-major), held in `precision`. No DARE is solved; the summary
  /// says only the node count. Throws std::invalid_argument when a size or value is wrong.
  GainSchedule(const GainScheduleOptions& options,
               int n,
               double step_s,
               const std::vector<double>& node_values,
               astro::TablePrecision precision = astro::TablePrecision::kDouble);

  /// Returns K at a table location (same indexing as ChiefEphemeris::Locate). Allocates nothing.
  GainMatrix Interpolate(astro::ChiefEphemeris::Location loc) const {
    if (precision_ == astro::TablePrecision::kSingle) {
      using MapF = Eigen::Map<const Eigen::Matrix<float, 3, 6, Eigen::RowMajor>>;
      const float* p = single_.data() + static_cast<std::size_t>(loc.index) * 18;
      const GainMatrix a = MapF(p).cast<double>();
      const GainMatrix b = MapF(p + 18).cast<double>();
      return a + loc.frac * (b - a);
    }
    const GainMatrix& a = gains_[loc.index];
    const GainMatrix& b = gains_[loc.index + 1];
    return a + loc.frac * (b - a);
  }

  /// K at node i in [0, size()].
  GainMatrix NodeGain(int i) const;
  /// The node gains as held, widened to double: (size() + 1) x 18, each K row-major.
  std::vector<double> NodeValues() const;
  astro::TablePrecision precision() const { return precision_; }
  /// Bytes of node values held in memory.
  std::size_t table_bytes() const;
  int size() const { return n_; }
  double node_step_s() const { return step_s_; }
  const GainScheduleOptions& options() const { return options_; }
  const GainScheduleSummary& summary() const { return summary_; }

 private:
  GainScheduleOptions options_;
  double step_s_;
  int n_ = 0;
  astro::TablePrecision precision_ = astro::TablePrecision::kDouble;
  std::vector<GainMatrix> gains_;  // n_ + 1 entries, the last repeats the first
  std::vector<float> single_;      // the same, 18 per node row-major, when precision_ is kSingle
  GainScheduleSummary summary_;
};

}  // namespace ltsg::control
