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
      ::ltsg::internal::ThrowRuntimeError("gain schedule: DARE at node " + std::to_string(i) +
                                          " (phase " + std::to_string(i * step_s_) +
                                          " s) failed: " + s.message);
    }
    if (s.spectral_radius >= 1.0) {
      ::ltsg::internal::ThrowRuntimeError("gain schedule: closed loop at node " +
                                          std::to_string(i) + " is not stable (spectral radius " +
                                          std::to_string(s.spectral_radius) + ")");
    }
    summary_.max_relative_residual = std::max(summary_.max_relative_residual, s.relative_residual);
    summary_.max_spectral_radius = std::max(summary_.max_spectral_radius, s.spectral_radius);
    summary_.max_iterations = std::max(summary_.max_iterations, s.iterations);
  }
  gains_[static_cast<std::size_t>(n)] = gains_[0];
  n_ = n;
  summary_.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

GainSchedule::GainSchedule(const GainScheduleOptions& options,
                           int n,
                           double step_s,
                           const std::vector<double>& node_values,
                           astro::TablePrecision precision)
    : options_(options), step_s_(step_s), n_(n), precision_(precision) {
  options.Validate();
  LTSG_CHECK_ARG(n >= 1, "gain schedule: at least one interval");
  LTSG_CHECK_ARG(step_s > 0.0 && std::isfinite(step_s), "gain schedule: node step must be > 0");
  LTSG_CHECK_SIZE(node_values.size(), (static_cast<std::size_t>(n) + 1) * 18,
                  "gain schedule node values");
  for (const double v : node_values) LTSG_CHECK_ARG(std::isfinite(v), "gain values must be finite");
  summary_.nodes = n;
  if (precision == astro::TablePrecision::kSingle) {
    single_.assign(node_values.begin(), node_values.end());  // rounds to nearest
    return;
  }
  gains_.resize(static_cast<std::size_t>(n) + 1);
  for (std::size_t i = 0; i < gains_.size(); ++i)
    gains_[i] =
        Eigen::Map<const Eigen::Matrix<double, 3, 6, Eigen::RowMajor>>(&node_values[i * 18]);
}

GainMatrix GainSchedule::NodeGain(int i) const {
  LTSG_CHECK_ARG(i >= 0 && i <= n_, "gain node index out of range");
  if (precision_ == astro::TablePrecision::kSingle)
    return Eigen::Map<const Eigen::Matrix<float, 3, 6, Eigen::RowMajor>>(
               single_.data() + static_cast<std::size_t>(i) * 18)
        .cast<double>();
  return gains_[static_cast<std::size_t>(i)];
}

std::vector<double> GainSchedule::NodeValues() const {
  if (precision_ == astro::TablePrecision::kSingle) return {single_.begin(), single_.end()};
  std::vector<double> v;
  v.reserve(gains_.size() * 18);
  for (const GainMatrix& K : gains_)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 6; ++c) v.push_back(K(r, c));
  return v;
}

std::size_t GainSchedule::table_bytes() const {
  return precision_ == astro::TablePrecision::kSingle ? single_.size() * sizeof(float)
                                                      : gains_.size() * sizeof(GainMatrix);
}

}  // namespace ltsg::control
