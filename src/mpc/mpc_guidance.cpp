// SPDX-License-Identifier: MIT
#include "ltsg/mpc/mpc_guidance.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>

#include "ltsg/control/linearization.hpp"
#include "ltsg/control/zoh.hpp"
#include "ltsg/mpc/polytopes.hpp"

namespace ltsg::mpc {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double Angle(const Vector3& a, const Vector3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

int PeriodSteps(const governor::ClosedLoopModel& model, const MpcOptions& o) {
  o.Validate();
  const double ratio = o.sample_s / model.dt_s();
  const long steps = std::lround(ratio);
  if (steps < 1 || std::abs(ratio - static_cast<double>(steps)) > 1e-9 * ratio)
    throw std::invalid_argument("mpc.sample_s must be an integer multiple of controller.dt_s");
  const double alpha = model.constraints().options().cone_half_angle_rad;
  if (o.cone_margin_deg * kDeg >= alpha)
    throw std::invalid_argument("mpc.cone_margin_deg leaves no cone inside the half-angle");
  return static_cast<int>(steps);
}

}  // namespace

MpcGuidance::MpcGuidance(const governor::ClosedLoopModel& model, const MpcOptions& options)
    : model_(model),
      options_(options),
      period_steps_(PeriodSteps(model, options)),
      solver_(options.max_iterations),
      relaxed_solver_(options.max_iterations) {}

PlanProblem MpcGuidance::ProblemAt(long k, const State& deputy) const {
  const auto& c = model_.constraints().options();
  const int n = options_.horizon;
  const double ts = options_.sample_s;
  const double t0 = model_.TimeOfStep(k);
  const double sign = model_.shift_sign();  // docking axis +-v_c / |v_c| (SPEC §4)
  std::vector<State> chief(static_cast<std::size_t>(n) + 2);
  std::vector<Vector3> axis(chief.size());
  for (std::size_t j = 0; j < chief.size(); ++j) {
    chief[j] = model_.ephemeris().StateAt(t0 + static_cast<double>(j) * ts);
    axis[j] = sign * chief[j].tail<3>().normalized();
  }
  PlanProblem p;
  p.x0 = deputy - chief[0];
  p.sample_s = ts;
  p.u_max_km_s2 = c.u_max_km_s2;
  p.g2_1_s = c.g2_1_s;
  p.g3_km_s = c.g3_km_s;
  p.contact_speed_km_s = options_.contact_speed_km_s;
  p.speed_gain_1_s = options_.speed_gain_1_s;
  p.tracking_m_s_per_km = options_.tracking_m_s_per_km;
  p.terminal_factor = options_.terminal_factor;
  // A pyramid narrower than the cone by the margin and by the axis's turn over its chords.
  auto half_angle = [&](double turn) {
    return std::max(c.cone_half_angle_rad - options_.cone_margin_deg * kDeg - turn,
                    0.05 * c.cone_half_angle_rad);
  };
  for (int j = 0; j < n; ++j) {
    const auto J = static_cast<std::size_t>(j);
    // Transition over one plan step about the Chief at its midpoint (second order in ts).
    const State mid = model_.ephemeris().StateAt(t0 + (static_cast<double>(j) + 0.5) * ts);
    const control::DiscreteSystem d = control::DiscretizeZoh(
        control::LinearizeTwoBody(mid.head<3>(), model_.options().mu_km3_s2), ts);
    p.phi.push_back(d.A_d);
    p.gamma.push_back(d.B_d);
    // To the step's midpoint, about the Chief a quarter of the step in, and the pyramid there:
    // its chords reach back to x_j and on to x_{j+1}.
    const State quarter = model_.ephemeris().StateAt(t0 + (static_cast<double>(j) + 0.25) * ts);
    const control::DiscreteSystem h = control::DiscretizeZoh(
        control::LinearizeTwoBody(quarter.head<3>(), model_.options().mu_km3_s2), 0.5 * ts);
    p.phi_half.push_back(h.A_d);
    p.gamma_half.push_back(h.B_d);
    const Vector3 a_mid = sign * mid.tail<3>().normalized();
    const double turn_mid = std::max(Angle(a_mid, axis[J]), Angle(a_mid, axis[J + 1]));
    p.mid_faces.push_back(
        InscribedPyramid(a_mid, mid.head<3>(), half_angle(turn_mid), options_.cone_faces));
    // The state x_{j+1}: a pyramid narrower than the cone by the margin and by the axis's turn
    // to either neighbouring plan point, so the chords on both sides stay inside.
    const Vector3& a = axis[J + 1];
    const double turn = std::max(Angle(a, axis[J]), Angle(a, axis[J + 2]));
    p.axis.push_back(a);
    p.faces.push_back(
        InscribedPyramid(a, chief[J + 1].head<3>(), half_angle(turn), options_.cone_faces));
  }
  return p;
}

namespace {

// The inputs of every step of an optimal plan, km/s^2.
std::vector<Vector3> InputsOf(const LpResult& r, int steps, double u_max_km_s2) {
  std::vector<Vector3> plan;
  for (int j = 0; j < steps; ++j) {
    const std::span<const double> step(r.x.data() + static_cast<std::ptrdiff_t>(j) * kColsPerStep,
                                       kColsPerStep);
    plan.push_back(FirstInput(step, u_max_km_s2));
  }
  return plan;
}

}  // namespace

sim::GuidanceUpdate MpcGuidance::Update(long k, const State& deputy) {
  const auto start = std::chrono::steady_clock::now();
  sim::GuidanceUpdate g;
  PlanProblem p = ProblemAt(k, deputy);
  g.outside_validity = !(p.x0.head<3>().norm() <= options_.max_range_km);
  const int faces = static_cast<int>(p.faces.front().size());
  LpResult r = solver_.Solve(BuildPlanLp(p), have_basis_, kColsPerStep, RowsPerStep(faces));
  g.iterations = r.iterations;
  g.solve = r.status;
  if (r.status == LpResult::Status::kOptimal) {
    have_basis_ = true;
  } else if (r.status == LpResult::Status::kInfeasible && options_.relax_m_s_per_km > 0.0) {
    // Infeasible (a start between the pyramid and the cone): the relaxed plan prices the
    // pyramid rows instead (docs/peers.md, "When it goes wrong").
    p.relax_m_s_per_km = options_.relax_m_s_per_km;
    r = relaxed_solver_.Solve(BuildPlanLp(p), false);
    g.iterations += r.iterations;
    g.relaxed = r.status == LpResult::Status::kOptimal;
  }
  if (r.status == LpResult::Status::kOptimal) {
    plan_ = InputsOf(r, p.steps(), p.u_max_km_s2);
    plan_next_ = 1;
    g.u_km_s2 = plan_.front();
  } else {  // fallback (docs/peers.md): the last plan's next input while it lasts, then none
    g.fallback = true;
    g.u_km_s2 = plan_next_ < plan_.size() ? plan_[plan_next_++] : Vector3::Zero();
  }
  g.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return g;
}

}  // namespace ltsg::mpc
