// SPDX-License-Identifier: MIT
// Tabulated Chief ephemeris over one period with cubic Hermite interpolation (SPEC §3: "or a
// table of it: the orbit is periodic"). The hot path reads X_c(t) and X_c(t + t_back) here.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "ltsg/astro/kepler.hpp"
#include "ltsg/common/types.hpp"

namespace ltsg::astro {

/// How a table (ephemeris, gains) holds its node values in memory (docs/flight.md, "Memory").
/// Interpolation always computes in double; single halves the table and rounds every node.
enum class TablePrecision : std::uint8_t { kDouble = 0, kSingle = 1 };
const char* ToString(TablePrecision p);  ///< "double", "single"

/// Exact Kepler states at N equally spaced nodes of one period, interpolated with cubic
/// Hermite polynomials (position from r and v, velocity from v and the two-body acceleration).
/// Interpolation error ~ h^4 n^4 r / 384: about 1e-10 km at h = 1 s in LEO and at Molniya's
/// perigee. Immutable after construction; share one instance between threads.
class ChiefEphemeris {
 public:
  /// Position on the table: node index in [0, size) and fraction in [0, 1].
  struct Location {
    int index = 0;
    double frac = 0.0;
  };

  /// Tabulates `orbit` at N = ceil(period / max_step_s) nodes. Precondition: max_step_s > 0.
  ChiefEphemeris(const KeplerOrbit& orbit, double max_step_s);

  /// Rebuilds a table from NodeValues() of one (docs/flight.md): `n` intervals, (n + 1) x 9
  /// values row-major (r km, v km/s, a km/s^2), held in `precision`. Throws
  /// std::invalid_argument when n < 1 or the count is not (n + 1) x 9.
  ChiefEphemeris(const KeplerOrbit& orbit,
                 int n,
                 const std::vector<double>& node_values,
                 TablePrecision precision = TablePrecision::kDouble);

  /// Returns the table location of time t_s (any t, reduced modulo the period).
  Location Locate(double t_s) const {
    double u = t_s * inv_step_;
    u -= n_ * std::floor(u * inv_n_);
    int i = static_cast<int>(u);
    if (i >= n_) i = n_ - 1;  // u within rounding of n
    if (i < 0) i = 0;
    return {i, u - i};
  }

  /// Returns the interpolated ECI state at a location. Allocates nothing.
  State Interpolate(Location loc) const {
    if (precision_ == TablePrecision::kSingle) {  // widened to double node by node
      double a[9], b[9];
      const float* p = single_.data() + static_cast<std::size_t>(loc.index) * 9;
      for (int k = 0; k < 9; ++k) {
        a[k] = p[k];
        b[k] = p[9 + k];
      }
      return Hermite(a, b, loc.frac);
    }
    return Hermite(nodes_[loc.index].x, nodes_[loc.index + 1].x, loc.frac);
  }

  /// Returns the interpolated ECI state at time t_s.
  State StateAt(double t_s) const { return Interpolate(Locate(t_s)); }

  /// Returns the state of node i in [0, size()] (exact Kepler, or as the table was given).
  State NodeState(int i) const;

  /// The node values as held, widened to double: (size() + 1) x 9, row-major.
  std::vector<double> NodeValues() const;
  TablePrecision precision() const { return precision_; }
  /// Bytes of node values held in memory.
  std::size_t table_bytes() const;

  int size() const { return n_; }
  double step_s() const { return step_s_; }
  double period_s() const { return orbit_.period_s(); }
  const KeplerOrbit& orbit() const { return orbit_; }

 private:
  struct Node {
    double x[9];  // r km, v km/s, a km/s^2
  };
  // Cubic Hermite between nodes a and b at fraction f. Each node stores [r, v, a] contiguously,
  // so [r, v] and [v, a] are overlapping 6-vectors:
  // x = h00 [r;v]_a + h10 [v;a]_a + h01 [r;v]_b + h11 [v;a]_b (vectorizes).
  State Hermite(const double* a, const double* b, double f) const {
    const double g = 1.0 - f;
    const double h00 = (1.0 + 2.0 * f) * g * g;
    const double h10 = f * g * g * step_s_;
    const double h01 = f * f * (3.0 - 2.0 * f);
    const double h11 = -f * f * g * step_s_;
    using Map6 = Eigen::Map<const State>;
    return h00 * Map6(a) + h10 * Map6(a + 3) + h01 * Map6(b) + h11 * Map6(b + 3);
  }
  KeplerOrbit orbit_;
  int n_;
  double step_s_;
  double inv_step_;
  double inv_n_;
  TablePrecision precision_ = TablePrecision::kDouble;
  std::vector<Node> nodes_;    // n_ + 1 nodes; the last repeats the first one period later
  std::vector<float> single_;  // the same, 9 per node, when precision_ is kSingle
};

}  // namespace ltsg::astro
