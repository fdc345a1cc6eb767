// SPDX-License-Identifier: MIT
// The checks of a scenario that no single key can make (README "Scenario file format"): each
// failure names the key to change and why.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "config/scenario_internal.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::config::internal {
namespace {

// Memory per table node: ephemeris (9 doubles), gain (18), and the certificate's Jacobians
// while it is built (54); per mission step: one recorded TrajectorySample.
constexpr double kBytesPerTableNode = 8.0 * (9 + 18 + 54);
constexpr double kMaxModelBytes = 4.0 * (1u << 30);    // 4 GiB
constexpr double kMaxHorizonSteps = 1e7;               // one prediction: ~1 s at 100 ns a step
constexpr double kMaxMissionBytes = 4.0 * (1u << 30);  // the recorded time histories

// Largest ratio of two LQR weights: past it the Riccati iteration works with a matrix whose
// condition number exceeds what a double resolves (16 digits) and its iterate stops being finite.
constexpr double kMaxWeightRatio = 1e12;
// Largest navigation velocity noise accepted, km/s: far above any rendezvous relative speed.
constexpr double kMaxNavVelocitySigmaKmS = 1.0;

}  // namespace

// Sizes derived from the input, estimated before anything is allocated or flown: a scenario
// that would not fit in memory, or whose one prediction would take hours, is an input error
// naming the key and the estimate.
void CheckSizes(const Scenario& s, const Loader& loader) {
  const double body_radius_km = s.body_radius_km;
  const auto& cl = s.closed_loop;
  const double perigee = s.chief.a_km * (1.0 - s.chief.e);
  if (!(perigee > body_radius_km))
    loader.Fail("chief.a_km",
                fmt::format("= {}: the perigee a (1 - e) = {:.6g} km is inside the central body "
                            "(chief.body_radius_km = {})",
                            FormatDouble(s.chief.a_km), perigee, FormatDouble(body_radius_km)));
  const double period =
      2.0 * std::numbers::pi * std::sqrt(std::pow(s.chief.a_km, 3) / cl.mu_km3_s2);
  const double nodes = std::ceil(period / cl.table_step_s);
  if (nodes * kBytesPerTableNode > kMaxModelBytes)
    loader.Fail("controller.table_step_s",
                fmt::format("= {}: one Chief period ({:.6g} s) would take {:.3g} table nodes, "
                            "about {:.3g} GB (at most {:.3g} GB)",
                            FormatDouble(cl.table_step_s), period, nodes,
                            nodes * kBytesPerTableNode / 1e9, kMaxModelBytes / 1e9));
  const double horizon = std::ceil(period / cl.dt_s);
  if (horizon > kMaxHorizonSteps)
    loader.Fail("controller.dt_s",
                fmt::format("= {}: one prediction would take {:.3g} control steps (one Chief "
                            "period of {:.6g} s; at most {:.3g})",
                            FormatDouble(cl.dt_s), horizon, period, kMaxHorizonSteps));
  const double steps = std::ceil(s.mission.duration_periods * period / cl.dt_s);
  const double bytes = steps * static_cast<double>(sizeof(sim::TrajectorySample));
  if (bytes > kMaxMissionBytes)
    loader.Fail("mission.duration_periods",
                fmt::format("= {}: {:.3g} control steps, whose time histories take about {:.3g} "
                            "GB (at most {:.3g} GB)",
                            FormatDouble(s.mission.duration_periods), steps, bytes / 1e9,
                            kMaxMissionBytes / 1e9));
  // The bisection ends when its bracket is below the tolerance: a tolerance under the
  // resolution of a double at half a period never would.
  const double resolution = std::ldexp(0.5 * period, -52);
  if (s.tsg.tolerance_s < resolution)
    loader.Fail("governor.tolerance_s",
                fmt::format("= {}: below the resolution of a shift of half a period ({:.3g} s), "
                            "where the bisection could not end",
                            FormatDouble(s.tsg.tolerance_s), resolution));
}

// Every position axis weighted (else a position mode is undetectable) and no two weights further
// apart than kMaxWeightRatio.
void CheckWeights(const Scenario& s, const Loader& loader) {
  const Eigen::Matrix<double, 6, 1>& q = s.closed_loop.gains.q_diag;
  const Eigen::Vector3d& r = s.closed_loop.gains.r_diag;
  for (int i = 0; i < 3; ++i)
    if (!(q[i] > 0.0))
      loader.Fail("controller.q_diag",
                  fmt::format("entry {} (position axis {}) = {}: every position axis needs a "
                              "positive weight, or the LQR cannot see it (the DARE has no "
                              "stabilizing solution)",
                              i, i, FormatDouble(q[i])));
  double lo = r.minCoeff(), hi = r.maxCoeff();
  for (int i = 0; i < 6; ++i)
    if (q[i] > 0.0) {
      lo = std::min(lo, q[i]);
      hi = std::max(hi, q[i]);
    }
  if (hi > kMaxWeightRatio * lo)
    loader.Fail(lo == r.minCoeff() ? "controller.r_diag" : "controller.q_diag",
                fmt::format("the weights of controller.q_diag and controller.r_diag span {:.3g} "
                            "to {:.3g}, a ratio above {:.0e}: the Riccati iteration cannot "
                            "resolve it in double precision",
                            lo, hi, kMaxWeightRatio));
}

// The tightenings leave a constraint to fly and a docking to reach.
void CheckFaults(const Scenario& s, const Loader& loader) {
  const auto& c = s.closed_loop.constraints;
  const auto& f = s.mission.faults;
  if (f.tighten_cone_deg * std::numbers::pi / 180.0 >= c.cone_half_angle_rad) {
    loader.Fail("faults.tighten_cone_deg",
                fmt::format("= {}: must be below constraints.cone_half_angle_deg",
                            FormatDouble(f.tighten_cone_deg)));
  }
  if (f.tighten_g3_km_s > c.g3_km_s) {
    loader.Fail("faults.tighten_g3_km_s", fmt::format("= {}: must be at most constraints.g3_km_s",
                                                      FormatDouble(f.tighten_g3_km_s)));
  }
  if (f.tighten_position_km > c.r_contact_km) {
    loader.Fail("faults.tighten_position_km",
                fmt::format("= {}: must be at most constraints.r_contact_km",
                            FormatDouble(f.tighten_position_km)));
  }
  // The governor's tightened constraints (the checks above keep Tightened from throwing): the
  // eroded cone's apex lies margin / sin(alpha') behind the Chief; beyond the shrunk contact
  // radius no position is both in the cone and docked, and the approach would stall.
  const constraints::ConstraintOptions tight = f.Tightened(c);
  const double sin_t = std::sin(tight.cone_half_angle_rad);
  if (tight.cone_margin_km > 0.0 && tight.cone_margin_km / sin_t >= tight.r_contact_km) {
    loader.Fail("faults.tighten_position_km",
                fmt::format("= {}: the eroded cone's apex ({:.4g} km from the Chief) lies outside "
                            "the shrunk contact radius ({:.4g} km), so docking is impossible; "
                            "keep it below {:.4g} km",
                            FormatDouble(f.tighten_position_km), tight.cone_margin_km / sin_t,
                            tight.r_contact_km, c.r_contact_km / (1.0 + 1.0 / sin_t)));
  }
}

namespace {

// [mpc] against the controller and the cone (docs/peers.md).
void CheckMpc(const Scenario& s, const Loader& loader) {
  const double ratio = s.mpc.sample_s / s.closed_loop.dt_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * std::max(1.0, ratio) || std::round(ratio) < 1.0)
    loader.Fail("mpc.sample_s",
                fmt::format("= {}: must be a positive integer multiple of controller.dt_s = {}",
                            FormatDouble(s.mpc.sample_s), FormatDouble(s.closed_loop.dt_s)));
  const double half_deg = s.closed_loop.constraints.cone_half_angle_rad * 180.0 / std::numbers::pi;
  if (!(s.mpc.cone_margin_deg < half_deg))
    loader.Fail("mpc.cone_margin_deg",
                fmt::format("= {}: leaves no cone inside constraints.cone_half_angle_deg = {}",
                            FormatDouble(s.mpc.cone_margin_deg), FormatDouble(half_deg)));
}

}  // namespace

void CheckAcrossKeys(const Scenario& s, const Loader& loader) {
  const auto& cl = s.closed_loop;
  const double ratio = s.update_period_s / cl.dt_s;
  const double rounded = std::round(ratio);
  if (std::abs(ratio - rounded) > 1e-9 * std::max(1.0, ratio) || rounded < 1.0) {
    loader.Fail("governor.update_period_s",
                fmt::format("= {}: must be a positive integer multiple of controller.dt_s = {}",
                            FormatDouble(s.update_period_s), FormatDouble(cl.dt_s)));
  }
  const double period_s =
      2.0 * std::numbers::pi * std::sqrt(std::pow(s.chief.a_km, 3) / cl.mu_km3_s2);
  if (s.update_period_s > period_s)
    loader.Fail("governor.update_period_s",
                fmt::format("= {}: longer than one Chief period ({:.6g} s), the horizon every "
                            "update verifies",
                            FormatDouble(s.update_period_s), period_s));
  CheckWeights(s, loader);
  CheckMpc(s, loader);
  if (!(cl.constraints.r_contact_km < cl.constraints.g1_km))
    loader.Fail(
        "constraints.r_contact_km",
        fmt::format("= {}: must be below constraints.g1_km = {} (contact happens inside "
                    "the soft-docking range)",
                    FormatDouble(cl.constraints.r_contact_km), FormatDouble(cl.constraints.g1_km)));
  const double range_km = s.deputy_mean.dr_eci_km.norm();
  if (s.mission.faults.nav_position_sigma_km > 0.0 &&
      s.mission.faults.nav_position_sigma_km >= range_km)
    loader.Fail("faults.nav_position_sigma_km",
                fmt::format("= {}: must be below the initial range |deputy.dr_eci_km| = {:.6g} "
                            "km (an error as large as the range leaves nothing to navigate by)",
                            FormatDouble(s.mission.faults.nav_position_sigma_km), range_km));
  if (s.mission.faults.nav_velocity_sigma_km_s > kMaxNavVelocitySigmaKmS)
    loader.Fail("faults.nav_velocity_sigma_km_s",
                fmt::format("= {}: must be at most {} km/s (relative speeds of a rendezvous are "
                            "far below)",
                            FormatDouble(s.mission.faults.nav_velocity_sigma_km_s),
                            kMaxNavVelocitySigmaKmS));
  CheckSizes(s, loader);
  CheckFaults(s, loader);
}

}  // namespace ltsg::config::internal
