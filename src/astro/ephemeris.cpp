// SPDX-License-Identifier: MIT
#include "ltsg/astro/ephemeris.hpp"

#include "ltsg/astro/two_body.hpp"
#include "ltsg/common/check.hpp"

namespace ltsg::astro {

ChiefEphemeris::ChiefEphemeris(const KeplerOrbit& orbit, double max_step_s) : orbit_(orbit) {
  LTSG_CHECK_ARG(max_step_s > 0.0 && std::isfinite(max_step_s), "max_step_s must be > 0");
  const double period = orbit.period_s();
  n_ = static_cast<int>(std::ceil(period / max_step_s));
  step_s_ = period / n_;
  inv_step_ = 1.0 / step_s_;
  inv_n_ = 1.0 / n_;
  nodes_.resize(static_cast<std::size_t>(n_) + 1);
  for (int i = 0; i <= n_; ++i) {
    // The last node is the first one again, so interpolation never wraps an index.
    const State x = orbit.StateAt(i == n_ ? 0.0 : i * step_s_);
    const Vector3 acc = TwoBodyAcceleration(Position(x), orbit.mu_km3_s2());
    Node& node = nodes_[static_cast<std::size_t>(i)];
    for (int k = 0; k < 6; ++k) node.x[k] = x[k];
    for (int k = 0; k < 3; ++k) node.x[6 + k] = acc[k];
  }
}

const char* ToString(TablePrecision p) {
  return p == TablePrecision::kSingle ? "single" : "double";
}

ChiefEphemeris::ChiefEphemeris(const KeplerOrbit& orbit,
                               int n,
                               const std::vector<double>& node_values,
                               TablePrecision precision)
    : orbit_(orbit), n_(n), precision_(precision) {
  LTSG_CHECK_ARG(n >= 1, "ephemeris: at least one interval");
  LTSG_CHECK_SIZE(node_values.size(), (static_cast<std::size_t>(n) + 1) * 9,
                  "ephemeris node values");
  step_s_ = orbit.period_s() / n_;
  inv_step_ = 1.0 / step_s_;
  inv_n_ = 1.0 / n_;
  if (precision == TablePrecision::kSingle) {
    single_.assign(node_values.begin(), node_values.end());  // rounds to nearest
    return;
  }
  nodes_.resize(static_cast<std::size_t>(n_) + 1);
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    for (std::size_t k = 0; k < 9; ++k) nodes_[i].x[k] = node_values[i * 9 + k];
}

std::vector<double> ChiefEphemeris::NodeValues() const {
  if (precision_ == TablePrecision::kSingle) return {single_.begin(), single_.end()};
  std::vector<double> v;
  v.reserve(nodes_.size() * 9);
  for (const Node& node : nodes_) v.insert(v.end(), node.x, node.x + 9);
  return v;
}

std::size_t ChiefEphemeris::table_bytes() const {
  return precision_ == TablePrecision::kSingle ? single_.size() * sizeof(float)
                                               : nodes_.size() * sizeof(Node);
}

State ChiefEphemeris::NodeState(int i) const {
  LTSG_CHECK_ARG(i >= 0 && i <= n_, "node index out of range");
  if (precision_ == TablePrecision::kSingle) {
    State x;
    for (int k = 0; k < 6; ++k) x[k] = single_[static_cast<std::size_t>(i) * 9 + k];
    return x;
  }
  const Node& node = nodes_[static_cast<std::size_t>(i)];
  return Eigen::Map<const State>(node.x);
}

}  // namespace ltsg::astro
