// SPDX-License-Identifier: MIT
#include "ltsg/governor/closed_loop_model.hpp"

#include <cmath>
#include <utility>

#include "ltsg/common/check.hpp"

namespace ltsg::governor {

void ClosedLoopOptions::Validate() const {
  LTSG_CHECK_ARG(mu_km3_s2 > 0.0 && std::isfinite(mu_km3_s2), "mu_km3_s2 must be > 0");
  LTSG_CHECK_ARG(dt_s > 0.0 && std::isfinite(dt_s), "controller.dt_s must be > 0");
  LTSG_CHECK_ARG(substeps >= 1, "controller.substeps must be >= 1");
  LTSG_CHECK_ARG(table_step_s > 0.0 && std::isfinite(table_step_s),
                 "controller.table_step_s must be > 0");
  gains.Validate();
  constraints.Validate();
}

ClosedLoopModel::ClosedLoopModel(const astro::OrbitalElements& chief,
                                 const ClosedLoopOptions& options)
    : options_(options), dt_s_(options.dt_s), constraints_(options.constraints) {
  options.Validate();
  options_.gains.dt_s = options.dt_s;
  ephemeris_ = std::make_shared<const astro::ChiefEphemeris>(
      astro::KeplerOrbit(chief, options.mu_km3_s2), options.table_step_s);
  gains_ = std::make_shared<const control::GainSchedule>(*ephemeris_, options_.gains);
  horizon_steps_ = static_cast<int>(std::ceil(ephemeris_->period_s() / dt_s_));
}

ClosedLoopModel::ClosedLoopModel(const ClosedLoopOptions& options,
                                 std::shared_ptr<const astro::ChiefEphemeris> ephemeris,
                                 std::shared_ptr<const control::GainSchedule> gains)
    : options_(options),
      dt_s_(options.dt_s),
      ephemeris_(std::move(ephemeris)),
      gains_(std::move(gains)),
      constraints_(options.constraints) {
  options.Validate();
  options_.gains.dt_s = options.dt_s;
  LTSG_CHECK_ARG(ephemeris_ != nullptr && gains_ != nullptr, "closed loop: tables missing");
  LTSG_CHECK_ARG(
      gains_->size() == ephemeris_->size() && gains_->node_step_s() == ephemeris_->step_s(),
      "closed loop: the gain table and the ephemeris must share one node grid");
  horizon_steps_ = static_cast<int>(std::ceil(ephemeris_->period_s() / dt_s_));
}

ClosedLoopModel ClosedLoopModel::WithConstraints(const constraints::ConstraintOptions& c) const {
  c.Validate();
  ClosedLoopModel m = *this;
  m.options_.constraints = c;
  m.constraints_ = constraints::ConstraintSet(c);
  return m;
}

}  // namespace ltsg::governor
