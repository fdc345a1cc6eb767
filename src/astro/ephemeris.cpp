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

State ChiefEphemeris::NodeState(int i) const {
  LTSG_CHECK_ARG(i >= 0 && i <= n_, "node index out of range");
  const Node& node = nodes_[static_cast<std::size_t>(i)];
  return Eigen::Map<const State>(node.x);
}

}  // namespace ltsg::astro
