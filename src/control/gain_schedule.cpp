// SPDX-License-Identifier: MIT
#include "ltsg/control/gain_schedule.hpp"

#include <chrono>
#include <stdexcept>

#include "ltsg/common/check.hpp"
#include "ltsg/control/linearization.hpp"
#include "ltsg/control/zoh.hpp"

namespace ltsg::control {

void GainScheduleOptions::Validate() const {
  LTSG_CHECK_ARG(dt_s > 0.0 && std::isfinite(dt_s), "controller.dt_s must be > 0");
  LTSG_CHECK_ARG((q_diag.array() >= 0.0).all() && q_diag.allFinite(),
                 "controller.q_diag entries must be >= 0");
  LTSG_CHECK_ARG((r_diag.array() > 0.0).all() && r_diag.allFinite(),
                 "controller.r_diag entries must be > 0");
}

GainSchedule::GainSchedule(const astro::ChiefEphemeris& ephemeris,
                           const GainScheduleOptions& options)
    : options_(options), step_s_(ephemeris.step_s()) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  const int n = ephemeris.size();
  const double mu = ephemeris.orbit().mu_km3_s2();
  const Matrix6 Q = options.q_diag.asDiagonal();
  const Matrix3 R = options.r_diag.asDiagonal();
  gains_.resize(static_cast<std::size_t>(n) + 1);
  summary_.nodes = n;
  for (int i = 0; i < n; ++i) {
    const State ref = ephemeris.NodeState(i);
    const DiscreteSystem d = DiscretizeZoh(LinearizeTwoBody(Position(ref), mu), options.dt_s);
    Matrix6 S;
    const DareSummary s = SolveDare(d.A_d, d.B_d, Q, R, options.dare, &S, &gains_[i]);
    if (!s.converged()) {
      throw std::runtime_error("gain schedule: DARE at node " + std::to_string(i) + " (phase " +
                               std::to_string(i * step_s_) + " s) failed: " + s.message);
    }
    if (s.spectral_radius >= 1.0) {
      throw std::runtime_error("gain schedule: closed loop at node " + std::to_string(i) +
                               " is not stable (spectral radius " +
                               std::to_string(s.spectral_radius) + ")");
    }
    summary_.max_relative_residual = std::max(summary_.max_relative_residual, s.relative_residual);
    summary_.max_spectral_radius = std::max(summary_.max_spectral_radius, s.spectral_radius);
    summary_.max_iterations = std::max(summary_.max_iterations, s.iterations);
  }
  gains_[static_cast<std::size_t>(n)] = gains_[0];
  summary_.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace ltsg::control
