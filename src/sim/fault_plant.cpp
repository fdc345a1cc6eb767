// SPDX-License-Identifier: MIT
#include "ltsg/sim/fault_plant.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <utility>

#include "ltsg/astro/frames.hpp"

namespace ltsg::sim {

FaultPlant::FaultPlant(const governor::ClosedLoopModel& model,
                       const FaultOptions& f,
                       const State& deputy0,
                       std::uint64_t seed,
                       std::uint64_t stream)
    : model_(&model),
      f_(f),
      dt_(model.dt_s()),
      mu_(model.options().mu_km3_s2),
      substeps_(model.options().substeps),
      gravity_{mu_, f.j2 ? f.j2_coefficient : 0.0, f.earth_radius_km},
      anchor_every_(f.reanchor_every_s > 0.0 ? std::max(1L, std::lround(f.reanchor_every_s / dt_))
                                             : 0L),
      rng_(seed, stream) {
  // Per-run draws, in a fixed order: thrust scale, misalignment direction, then the noise.
  scale_ = f.thrust_scale * (1.0 + f.thrust_scale_sigma * rng_.Normal());
  tilt_dir_ = Vector3(rng_.Normal(), rng_.Normal(), rng_.Normal());
  tilt_dir_.normalize();
  tilt_ = f.thrust_misalignment_deg * std::numbers::pi / 180.0;
  noisy_ = f.nav_position_sigma_km > 0.0 || f.nav_velocity_sigma_km_s > 0.0;
  filtered_ = noisy_ && f.nav_process_sigma_km_s2 > 0.0;
  if (filtered_) {
    gain_ =
        SteadyStateNavGain(dt_, std::max(f.nav_position_sigma_km, 1e-12),
                           std::max(f.nav_velocity_sigma_km_s, 1e-15), f.nav_process_sigma_km_s2);
  }
  compensate_ = f.actuation_delay_steps > 0 && f.delay_compensation;
  xc_ = model.ChiefAt(0);
  xd_ = deputy0;
  rel_est_ = Measure(xd_) - xc_;
  rel_prior_ = rel_est_;
  est_ = Remap(xc_, model.ChiefAt(0), xc_ + rel_est_);
}

State FaultPlant::Measure(const State& deputy) {  // the Chief's own state is known exactly
  State z = deputy;
  if (noisy_) {
    for (int i = 0; i < 3; ++i) z[i] += f_.nav_position_sigma_km * rng_.Normal();
    for (int i = 3; i < 6; ++i) z[i] += f_.nav_velocity_sigma_km_s * rng_.Normal();
  }
  return z;
}

// Maps an ECI state relative to `from` onto the Chief `to` through the rotating VNB frame.
State FaultPlant::Remap(const State& from, const State& to, const State& x) const {
  return astro::FromRotatingVnb(to, astro::ToRotatingVnb(from, x, mu_), mu_);
}

void FaultPlant::Sense(long k) {
  if (anchor_every_ > 0 && k % anchor_every_ == 0) {
    const auto start = std::chrono::steady_clock::now();
    offset_ = AnchorStep(*model_, xc_, k + offset_) - k;
    reanchor_max_offset_steps_ = std::max(reanchor_max_offset_steps_, std::abs(offset_));
    ++reanchors_;
    reanchor_time_s_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  const State z = Measure(xd_) - xc_;
  if (filtered_) {
    const State res = z - rel_prior_;
    rel_est_ = rel_prior_;
    rel_est_.head<3>() += gain_(0, 0) * res.head<3>() + gain_(0, 1) * res.tail<3>();
    rel_est_.tail<3>() += gain_(1, 0) * res.head<3>() + gain_(1, 1) * res.tail<3>();
  } else {
    rel_est_ = z;
  }
  est_ = Remap(xc_, model_->ChiefAt(k + offset_), xc_ + rel_est_);
}

State FaultPlant::CommandState(long k) const {
  if (!compensate_) return est_;
  const Matrix3 vnb_m = astro::VnbRotationFromEci(model_->ChiefAt(ModelStep(k)));
  return model_->Propagate(est_, vnb_m.transpose() * pending_vnb_);
}

void FaultPlant::Actuate(long m_cmd, const Vector3& u_model, Vector3* u_cmd, Vector3* u_act) {
  // The command executed in this period, as VNB components, and in the true frame.
  Vector3 u_vnb = astro::VnbRotationFromEci(model_->ChiefAt(m_cmd)) * u_model;
  if (f_.actuation_delay_steps > 0) std::swap(u_vnb, pending_vnb_);
  const Matrix3 vnb_true = astro::VnbRotationFromEci(xc_);
  *u_cmd = vnb_true.transpose() * u_vnb;
  *u_act = *u_cmd;
  if (tilt_ > 0.0 && u_act->squaredNorm() > 0.0) {  // turn by tilt_ toward tilt_dir_
    const Vector3 axis = u_act->cross(tilt_dir_);
    if (axis.squaredNorm() > 0.0)
      *u_act = Eigen::AngleAxisd(tilt_, axis.normalized()).toRotationMatrix() * *u_act;
  }
  *u_act *= scale_;
}

State FaultPlant::ToTrueFrame(long m, const State& x_model) const {
  return Remap(model_->ChiefAt(m), xc_, x_model);
}

void FaultPlant::Advance(const Vector3& u_cmd, const Vector3& u_act) {
  if (filtered_)
    rel_prior_ = model_->Propagate(xc_ + rel_est_, u_cmd) - model_->Propagate(xc_, Vector3::Zero());
  xc_ = astro::PropagateZohJ2(xc_, Vector3::Zero(), dt_, substeps_, gravity_);
  xd_ = astro::PropagateZohJ2(xd_, u_act, dt_, substeps_, gravity_);
}

}  // namespace ltsg::sim
