// SPDX-License-Identifier: MIT
// Fuel-optimal linear MPC (docs/peers.md): receding-horizon plans on the relative dynamics
// linearized about the Chief's own orbit (time-varying, so elliptic orbits work), 1-norm of the
// thrust plus the distance along the docking axis, under polyhedral inner approximations of the
// cone, thrust and speed constraints; one LP per plan, solved by CLP from the previous basis.
#pragma once

#include <vector>

#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/mpc/linear_program.hpp"
#include "ltsg/mpc/mpc_options.hpp"
#include "ltsg/sim/thrust_guidance.hpp"

namespace ltsg::mpc {

class MpcGuidance final : public sim::ThrustGuidance {
 public:
  /// `model` gives the Chief's ephemeris, the control period, mu and the constraints; it must
  /// outlive the guidance. Throws std::invalid_argument for bad options (sample_s not a
  /// multiple of the control period, a cone margin that leaves no cone).
  MpcGuidance(const governor::ClosedLoopModel& model, const MpcOptions& options);
  int period_steps() const override { return period_steps_; }
  sim::GuidanceUpdate Update(long k, const State& deputy) override;
  /// The plan of control step k from the Deputy's ECI state (for tests and benchmarks).
  PlanProblem ProblemAt(long k, const State& deputy) const;
  const MpcOptions& options() const { return options_; }

 private:
  const governor::ClosedLoopModel& model_;
  MpcOptions options_;
  int period_steps_;
  LpSolver solver_;
  LpSolver relaxed_solver_;  ///< the relaxed plans (another shape, solved cold)
  bool have_basis_ = false;
  std::vector<Vector3> plan_;  ///< the last optimal plan's inputs, km/s^2
  std::size_t plan_next_ = 0;  ///< its next unused input
};

}  // namespace ltsg::mpc
