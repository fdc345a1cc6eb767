// SPDX-License-Identifier: MIT
// The closed loop that the governor predicts and the plant flies (paper eqs. 4, 8, 11): the
// Deputy under u = sat(-K(phase_v) (X_d - X_v)), X_v(t) = X_c(t + t_back). One code path for both,
// so a prediction with t_back held reproduces the executed trajectory bit for bit.
#pragma once

#include <memory>

#include "ltsg/astro/ephemeris.hpp"
#include "ltsg/astro/integrators.hpp"
#include "ltsg/astro/orbital_elements.hpp"
#include "ltsg/common/types.hpp"
#include "ltsg/constraints/constraint_set.hpp"
#include "ltsg/control/gain_schedule.hpp"
#include "ltsg/control/saturation.hpp"

namespace ltsg::governor {

struct ClosedLoopOptions {
  /// Gravitational parameter, km^3/s^2 (> 0).
  double mu_km3_s2 = 398600.4418;
  /// Control period, s (> 0); also the DARE discretization step. SPEC §2: 1 s.
  double dt_s = 1.0;
  /// RK4 steps per control period (>= 1). SPEC §3.
  int substeps = 1;
  /// Largest spacing of the Chief ephemeris and gain table nodes, s (> 0).
  double table_step_s = 1.0;
  /// Q, R of the DTLQ controller (dt_s above overrides gains.dt_s).
  control::GainScheduleOptions gains;
  constraints::ConstraintOptions constraints;
  /// Throws std::invalid_argument naming the field when a value is out of range.
  void Validate() const;
};

/// Immutable model of the Chief orbit, the gain table and the constraints (Pinocchio "model").
/// Build once per scenario and share between threads; every method is const and allocation-free.
/// Times are step indices k (t = k dt_s from the Chief's epoch) so that the plant and every
/// prediction compute bit-identical times.
class ClosedLoopModel {
 public:
  /// Tabulates the Chief orbit and computes the gain schedule (one DARE per table node).
  /// Throws std::invalid_argument for bad options, std::runtime_error if a DARE fails.
  ClosedLoopModel(const astro::OrbitalElements& chief, const ClosedLoopOptions& options);

  /// The model over tables built elsewhere (a governor file, docs/flight.md): no DARE solved.
  /// Throws std::invalid_argument for bad options or when the tables do not share one node grid.
  ClosedLoopModel(const ClosedLoopOptions& options,
                  std::shared_ptr<const astro::ChiefEphemeris> ephemeris,
                  std::shared_ptr<const control::GainSchedule> gains);

  /// Returns the same model (tables shared, no recomputation) under other constraints, e.g.
  /// tightened ones for the governor's verification. Throws std::invalid_argument if invalid.
  ClosedLoopModel WithConstraints(const constraints::ConstraintOptions& c) const;

  double TimeOfStep(long k) const { return static_cast<double>(k) * dt_s_; }

  /// Returns the Chief's ECI state at step k.
  State ChiefAt(long k) const { return ephemeris_->StateAt(TimeOfStep(k)); }

  /// Returns the virtual target X_c(t_k + t_back) and writes the gain at its phase into *K.
  State VirtualTarget(long k, double t_back_s, GainMatrix* K) const {
    const auto loc = ephemeris_->Locate(TimeOfStep(k) + t_back_s);
    *K = gains_->Interpolate(loc);
    return ephemeris_->Interpolate(loc);
  }

  /// Returns the saturated DTLQ control at step k (km/s^2); writes X_v, the tracking error
  /// X_d - X_v and whether |K e| exceeded u_max when the pointers are non-null.
  Vector3 Control(long k,
                  const State& deputy,
                  double t_back_s,
                  State* virtual_target = nullptr,
                  State* error = nullptr,
                  bool* saturated = nullptr) const {
    GainMatrix K;
    const State xv = VirtualTarget(k, t_back_s, &K);
    const State e = deputy - xv;
    if (virtual_target != nullptr) *virtual_target = xv;
    if (error != nullptr) *error = e;
    return control::Saturate(-(K * e), options_.constraints.u_max_km_s2, saturated);
  }

  /// Advances the Deputy over one control period under the held control u.
  State Propagate(const State& deputy, const Vector3& u) const {
    return astro::PropagateZoh(deputy, u, dt_s_, options_.substeps, options_.mu_km3_s2);
  }

  /// Advances the m Deputy states x[0..m) over one control period, x[l] under u[l]: each as
  /// Propagate does, bit for bit, the lanes interleaved (astro::Rk4StepLanes).
  void PropagateLanes(int m, State* x, const Vector3* u) const {
    astro::PropagateZohLanes(m, x, u, dt_s_, options_.substeps, options_.mu_km3_s2);
  }

  /// Number of control steps covering one Chief period: ceil(period / dt).
  int horizon_steps() const { return horizon_steps_; }
  /// Sign of every admissible time shift (SPEC §5): -1 for -V-bar (t_back <= 0, the virtual
  /// target behind the Chief), +1 for +V-bar (t_back >= 0, ahead).
  double shift_sign() const { return constraints::SideSign(options_.constraints.approach); }
  /// Largest |t_back| the governor searches, s: half a period (a shift never wraps round the
  /// orbit, SPEC §5).
  double max_shift_s() const { return 0.5 * period_s(); }
  double dt_s() const { return dt_s_; }
  double period_s() const { return ephemeris_->period_s(); }
  const astro::ChiefEphemeris& ephemeris() const { return *ephemeris_; }
  const control::GainSchedule& gains() const { return *gains_; }
  const constraints::ConstraintSet& constraints() const { return constraints_; }
  const ClosedLoopOptions& options() const { return options_; }

 private:
  ClosedLoopOptions options_;
  double dt_s_;
  std::shared_ptr<const astro::ChiefEphemeris> ephemeris_;
  std::shared_ptr<const control::GainSchedule> gains_;
  constraints::ConstraintSet constraints_;
  int horizon_steps_;
};

}  // namespace ltsg::governor
