// SPDX-License-Identifier: MIT
// The fault plant (docs/robustness.md): the true Chief and Deputy integrated apart (two-body or
// J2), the relative state measured with noise and filtered, mapped into the governor's model
// frame at the anchored model step, and the command mapped back and applied with scale,
// misalignment and delay. RunMission drives it; the governor never sees it.
#pragma once

#include <cstdint>

#include "ltsg/astro/j2.hpp"
#include "ltsg/common/random.hpp"
#include "ltsg/common/types.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/sim/faults.hpp"

namespace ltsg::sim {

class FaultPlant {
 public:
  /// Draws the run's thrust scale and misalignment, then the first measurement, from the stream
  /// (seed, stream): the same run always gets the same faults.
  FaultPlant(const governor::ClosedLoopModel& model,
             const FaultOptions& faults,
             const State& deputy0,
             std::uint64_t seed,
             std::uint64_t stream);

  const State& chief() const { return xc_; }   ///< true Chief, ECI
  const State& deputy() const { return xd_; }  ///< true Deputy, ECI
  /// The navigation estimate of the Deputy in the model frame at ModelStep(k).
  const State& estimate() const { return est_; }
  long ModelStep(long k) const { return k + offset_; }
  /// A known one-step latency is compensated by commanding for the predicted next state.
  bool compensates_delay() const { return compensate_; }

  /// At step k > 0: re-anchors the model phase when due, measures and filters the relative
  /// state and maps it into the model frame.
  void Sense(long k);
  /// The model step and state a command computed at step k acts on: the present estimate, or
  /// with a compensated delay the state predicted one step ahead under the pending command.
  long CommandStep(long k) const { return compensate_ ? ModelStep(k) + 1 : ModelStep(k); }
  State CommandState(long k) const;
  /// Executes `u_model` (the controller's command, model-frame ECI at model step m_cmd): sets
  /// *u_cmd, the command in the true frame after the delay, and *u_act, what the thruster
  /// applies (misaligned, scaled); km/s^2.
  void Actuate(long m_cmd, const Vector3& u_model, Vector3* u_cmd, Vector3* u_act);
  /// Maps a model-frame state at model step m onto the true Chief.
  State ToTrueFrame(long m, const State& x_model) const;
  /// Integrates the true vehicles over one control period and predicts the filter.
  void Advance(const Vector3& u_cmd, const Vector3& u_act);

  int reanchors() const { return reanchors_; }
  double reanchor_time_s() const { return reanchor_time_s_; }
  long reanchor_max_offset_steps() const { return reanchor_max_offset_steps_; }

 private:
  State Measure(const State& deputy);
  State Remap(const State& from, const State& to, const State& x) const;

  const governor::ClosedLoopModel* model_;
  FaultOptions f_;
  double dt_, mu_;
  int substeps_;
  astro::J2Gravity gravity_;
  long anchor_every_;
  Random rng_;
  double scale_, tilt_;
  Vector3 tilt_dir_;
  bool noisy_, filtered_, compensate_;
  Eigen::Matrix2d gain_ = Eigen::Matrix2d::Identity();
  State xc_, xd_;    // true Chief and Deputy
  long offset_ = 0;  // model step = k + offset_
  // The filter runs on the relative state X_d - X_c (ECI), predicted with two-body gravity from
  // the measured Chief.
  State rel_est_, rel_prior_, est_;
  Vector3 pending_vnb_ = Vector3::Zero();  // delayed command, VNB components
  int reanchors_ = 0;
  double reanchor_time_s_ = 0.0;
  long reanchor_max_offset_steps_ = 0;
};

}  // namespace ltsg::sim
