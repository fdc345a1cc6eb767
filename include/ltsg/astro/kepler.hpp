// SPDX-License-Identifier: MIT
// Kepler's equation and exact two-body propagation of an elliptic orbit (SPEC §3: the Chief
// and every shifted Chief state come from this solution, never from numerical integration).
#pragma once

#include "ltsg/astro/orbital_elements.hpp"
#include "ltsg/common/types.hpp"

namespace ltsg::astro {

/// Solves M = E - e sin E for the eccentric anomaly E (rad), 0 <= e < 1.
/// Safeguarded Newton inside a bracket: converges for every M and e, including e = 0.99,
/// to |residual| <= 4 ulp of pi. Throws std::invalid_argument for e outside [0, 1) or NaN M.
double SolveKeplerElliptic(double mean_anomaly_rad, double e);

/// An unforced elliptic orbit with exact state at any time; t = 0 is the epoch of its elements.
/// Class invariant: 0 <= e < 1, a > 0, mu > 0. Immutable, safe to share between threads.
class KeplerOrbit {
 public:
  /// Precondition: elements.e in [0, 1), elements.a_km > 0, mu > 0 (throws otherwise).
  KeplerOrbit(const OrbitalElements& elements, double mu_km3_s2);

  /// Returns the ECI state at time t_s (s from epoch; any sign).
  State StateAt(double t_s) const;
  /// Returns the mean anomaly at t_s (rad, in [0, 2 pi)).
  double MeanAnomalyAt(double t_s) const;

  double period_s() const { return period_s_; }
  double mean_motion_rad_s() const { return n_rad_s_; }
  double mu_km3_s2() const { return mu_; }
  const OrbitalElements& elements() const { return elements_; }

 private:
  OrbitalElements elements_;
  double mu_;
  double n_rad_s_;
  double period_s_;
  double m0_rad_;
  Matrix3 eci_R_pqw_;  // perifocal (P, Q, W) -> ECI
};

}  // namespace ltsg::astro
