// SPDX-License-Identifier: MIT
// Faults and model mismatch in the plant (docs/robustness.md): J2 gravity that the
// governor's Keplerian model ignores, noisy relative navigation, thrust scale and direction
// errors, a one-step actuation delay. The onboard loop works in the Chief-relative VNB frame and
// re-anchors the phase of its Keplerian Chief model on the measured Chief state.
#pragma once

#include <Eigen/Core>

#include "ltsg/astro/j2.hpp"
#include "ltsg/common/types.hpp"
#include "ltsg/governor/closed_loop_model.hpp"

namespace ltsg::sim {

struct FaultOptions {
  /// J2 in the plant (Chief and Deputy); the governor still predicts with two-body gravity.
  bool j2 = false;
  double j2_coefficient = astro::kEarthJ2;
  double earth_radius_km = astro::kEarthRadius_km;
  /// White navigation noise on the relative state, per ECI axis, 1 sigma (km, km/s).
  double nav_position_sigma_km = 0.0;
  double nav_velocity_sigma_km_s = 0.0;
  /// Process noise (km/s^2, 1 sigma per axis) that tunes the steady-state Kalman filter of the
  /// relative state; 0 feeds the raw measurements to the controller and the governor. Default:
  /// the size of the thrust errors (1 deg of the 5e-4 km/s^2 limit is 8.7e-6 km/s^2), the largest
  /// acceleration the filter's two-body prediction does not know.
  double nav_process_sigma_km_s2 = 1e-5;
  /// Applied thrust = scale (1 + scale_sigma N(0,1), drawn once per run) x commanded.
  double thrust_scale = 1.0;
  double thrust_scale_sigma = 0.0;
  /// Fixed per-run misalignment: the thrust is turned by this angle, deg, toward a direction
  /// drawn once per run.
  double thrust_misalignment_deg = 0.0;
  /// Control periods between a command and its application (0 or 1).
  int actuation_delay_steps = 0;
  /// The onboard loop knows its latency and commands for the state predicted one step ahead.
  bool delay_compensation = true;
  /// Re-anchor the Chief model's phase on the measured Chief every this many seconds (0: never).
  double reanchor_every_s = 0.0;
  /// The governor verifies with the half-cone narrowed by this (deg) and g3 reduced by this
  /// (km/s); the executed trajectory is judged with the scenario's constraints.
  double tighten_cone_deg = 0.0;
  double tighten_g3_km_s = 0.0;
  /// The governor keeps a ball of this radius (km) around the predicted Deputy inside the cone,
  /// and counts it docked only this far inside the contact radius.
  double tighten_position_km = 0.0;

  /// True when the plant differs from the governor's model (J2, noise, thrust errors, delay).
  bool PlantFaulty() const;
  /// True when the governor verifies with tightened constraints.
  bool Tightens() const {
    return tighten_cone_deg > 0.0 || tighten_g3_km_s > 0.0 || tighten_position_km > 0.0;
  }
  /// Throws std::invalid_argument naming the field when a value is out of range.
  void Validate() const;
  /// Returns the governor's constraints: `nominal` tightened as above.
  constraints::ConstraintOptions Tightened(const constraints::ConstraintOptions& nominal) const;
};

/// Steady-state Kalman gain of one axis of a double integrator over dt_s, measuring position
/// and velocity: L = [[Lpp, Lpv], [Lvp, Lvv]], applied as x += L (z - x) per axis.
/// Precondition: sigmas > 0.
Eigen::Matrix2d SteadyStateNavGain(double dt_s,
                                   double position_sigma_km,
                                   double velocity_sigma_km_s,
                                   double process_sigma_km_s2);

/// Returns the model step whose Chief has the argument of latitude of `measured_chief`, found by
/// Newton steps from `guess`.
long AnchorStep(const governor::ClosedLoopModel& model, const State& measured_chief, long guess);

}  // namespace ltsg::sim
