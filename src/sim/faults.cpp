// SPDX-License-Identifier: MIT
#include "ltsg/sim/faults.hpp"

#include <cmath>
#include <numbers>

#include "ltsg/astro/frames.hpp"
#include "ltsg/common/check.hpp"

namespace ltsg::sim {

bool FaultOptions::PlantFaulty() const {
  return j2 || nav_position_sigma_km > 0.0 || nav_velocity_sigma_km_s > 0.0 ||
         thrust_scale != 1.0 || thrust_scale_sigma > 0.0 || thrust_misalignment_deg > 0.0 ||
         actuation_delay_steps > 0;
}

void FaultOptions::Validate() const {
  auto finite_ge0 = [](double x) { return std::isfinite(x) && x >= 0.0; };
  LTSG_CHECK_ARG(finite_ge0(j2_coefficient), "faults.j2_coefficient must be >= 0");
  LTSG_CHECK_ARG(std::isfinite(earth_radius_km) && earth_radius_km > 0.0,
                 "faults.earth_radius_km must be > 0");
  LTSG_CHECK_ARG(finite_ge0(nav_position_sigma_km), "faults.nav_position_sigma_km must be >= 0");
  LTSG_CHECK_ARG(finite_ge0(nav_velocity_sigma_km_s),
                 "faults.nav_velocity_sigma_km_s must be >= 0");
  LTSG_CHECK_ARG(finite_ge0(nav_process_sigma_km_s2),
                 "faults.nav_process_sigma_km_s2 must be >= 0");
  LTSG_CHECK_ARG(std::isfinite(thrust_scale) && thrust_scale > 0.0,
                 "faults.thrust_scale must be > 0");
  LTSG_CHECK_ARG(finite_ge0(thrust_scale_sigma) && thrust_scale_sigma < 0.2,
                 "faults.thrust_scale_sigma must be in [0, 0.2)");
  LTSG_CHECK_ARG(finite_ge0(thrust_misalignment_deg) && thrust_misalignment_deg < 90.0,
                 "faults.thrust_misalignment_deg must be in [0, 90)");
  LTSG_CHECK_ARG(actuation_delay_steps == 0 || actuation_delay_steps == 1,
                 "faults.actuation_delay_steps must be 0 or 1");
  LTSG_CHECK_ARG(finite_ge0(reanchor_every_s), "faults.reanchor_every_s must be >= 0");
  LTSG_CHECK_ARG(finite_ge0(tighten_cone_deg), "faults.tighten_cone_deg must be >= 0");
  LTSG_CHECK_ARG(finite_ge0(tighten_g3_km_s), "faults.tighten_g3_km_s must be >= 0");
  LTSG_CHECK_ARG(finite_ge0(tighten_position_km), "faults.tighten_position_km must be >= 0");
}

constraints::ConstraintOptions FaultOptions::Tightened(
    const constraints::ConstraintOptions& nominal) const {
  constraints::ConstraintOptions c = nominal;
  c.cone_half_angle_rad -= tighten_cone_deg * std::numbers::pi / 180.0;
  c.g3_km_s -= tighten_g3_km_s;
  c.cone_margin_km = nominal.cone_margin_km + tighten_position_km;
  c.r_contact_km -= tighten_position_km;
  LTSG_CHECK_ARG(c.cone_half_angle_rad > 0.0,
                 "faults.tighten_cone_deg must be below constraints.cone_half_angle_deg");
  LTSG_CHECK_ARG(c.g3_km_s >= 0.0, "faults.tighten_g3_km_s must be at most constraints.g3_km_s");
  LTSG_CHECK_ARG(c.r_contact_km >= 0.0,
                 "faults.tighten_position_km must be at most constraints.r_contact_km");
  return c;
}

Eigen::Matrix2d SteadyStateNavGain(double dt_s,
                                   double position_sigma_km,
                                   double velocity_sigma_km_s,
                                   double process_sigma_km_s2) {
  LTSG_CHECK_ARG(dt_s > 0.0 && position_sigma_km > 0.0 && velocity_sigma_km_s > 0.0,
                 "navigation filter: dt and measurement sigmas must be > 0");
  Eigen::Matrix2d F;
  F << 1.0, dt_s, 0.0, 1.0;
  const Eigen::Vector2d G(0.5 * dt_s * dt_s, dt_s);
  const Eigen::Matrix2d Q = G * G.transpose() * (process_sigma_km_s2 * process_sigma_km_s2);
  Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
  R(0, 0) = position_sigma_km * position_sigma_km;
  R(1, 1) = velocity_sigma_km_s * velocity_sigma_km_s;
  // Riccati recursion of the filter from P = R until the gain settles (a contraction: F is
  // detectable through H = I).
  Eigen::Matrix2d P = R;
  Eigen::Matrix2d L = Eigen::Matrix2d::Identity();
  for (int it = 0; it < 100000; ++it) {
    const Eigen::Matrix2d prior = F * P * F.transpose() + Q;
    const Eigen::Matrix2d next = prior * (prior + R).inverse();
    P = (Eigen::Matrix2d::Identity() - next) * prior;
    const double change = (next - L).cwiseAbs().maxCoeff();
    L = next;
    if (change < 1e-15) break;
  }
  return L;
}

long AnchorStep(const governor::ClosedLoopModel& model, const State& measured_chief, long guess) {
  const double target = astro::ArgumentOfLatitude(measured_chief);
  long m = guess;
  for (int it = 0; it < 4; ++it) {
    const State c = model.ChiefAt(m);
    double d = target - astro::ArgumentOfLatitude(c);
    d -= 2.0 * std::numbers::pi * std::round(d / (2.0 * std::numbers::pi));
    const double rate = Position(c).cross(Velocity(c)).norm() / Position(c).squaredNorm();  // rad/s
    const long step = std::lround(d / rate / model.dt_s());
    if (step == 0) break;
    m += step;
  }
  return m;
}

}  // namespace ltsg::sim
