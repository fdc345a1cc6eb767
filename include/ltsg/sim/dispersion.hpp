// SPDX-License-Identifier: MIT
// Monte Carlo dispersion of the Deputy's initial state and its feasibility filter (SPEC §2):
// X_d(t0) = X_c(t0) + mean + dX, dr ~ N(0, s_p^2 I), dv ~ N(0, s_v^2 I), s_p = f_p |dr|,
// s_v = f_v |dv|; or, beyond the SPEC, per-axis sigmas in the Chief's rotating VNB frame about
// the mean's VNB state. Draws that violate a constraint or have no feasible initial shift are
// redrawn.
#pragma once

#include <atomic>
#include <cstdint>

#include "ltsg/common/random.hpp"
#include "ltsg/common/types.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/governor/tsg_bisection.hpp"

namespace ltsg::sim {

struct DispersionOptions {
  /// s_p / |dr_mean| (>= 0). Paper: 0.1.
  double position_sigma_frac = 0.1;
  /// s_v / |dv_mean| (>= 0). Paper: 0.01.
  double velocity_sigma_frac = 0.01;
  /// Draws allowed per run before giving up (>= 1).
  int max_draws = 1000;
  /// When set, the draw is per axis in the Chief's rotating VNB frame instead: position sigmas
  /// (km) and velocity sigmas (km/s, as seen in the rotating frame), each >= 0; the fractions
  /// above are then unused.
  bool in_vnb = false;
  Vector3 position_sigma_vnb_km = Vector3::Zero();
  Vector3 velocity_sigma_vnb_km_s = Vector3::Zero();
  void Validate() const;
};

/// Mean initial relative state of the Deputy, ECI.
struct RelativeStart {
  Vector3 dr_eci_km = Vector3::Zero();
  Vector3 dv_eci_km_s = Vector3::Zero();
};

/// An accepted dispersed start.
struct DispersedStart {
  bool accepted = false;
  State deputy_eci;                             ///< X_d(t0) flown
  State relative_eci;                           ///< X_d(t0) - X_c(t0)
  int draws = 0;                                ///< draws made, accepted one included
  int rejected = 0;                             ///< draws - 1 when accepted
  bool interrupted = false;                     ///< `cancel` was set before a start was found
  governor::InitialShiftSummary initial_shift;  ///< of the accepted draw
};

/// Returns the Deputy's nominal ECI state at step k0 (no dispersion).
State NominalStart(const governor::ClosedLoopModel& model, long k0, const RelativeStart& mean);

/// One unfiltered draw of X_d(t0) - X_c(t0) (ECI) at step k0 from `rng`: six normals, position
/// then velocity, scaled as the options say (ECI fractions, or VNB per-axis sigmas).
State DrawRelativeStart(const governor::ClosedLoopModel& model,
                        long k0,
                        const RelativeStart& mean,
                        const DispersionOptions& options,
                        Random& rng);

/// Returns true when the state satisfies h1 and h3 at step k0.
bool SatisfiesConstraints(const governor::ClosedLoopModel& model, long k0, const State& deputy);

/// Draws starts for run `run_index` of `master_seed` until one passes the filter (constraints at
/// t0 and a feasible initial shift). accepted = false after max_draws failures, or once `cancel`
/// is set (checked before every draw; `interrupted` says so).
DispersedStart DrawFeasibleStart(const governor::ClosedLoopModel& model,
                                 long k0,
                                 const RelativeStart& mean,
                                 const DispersionOptions& options,
                                 const governor::TsgOptions& tsg,
                                 std::uint64_t master_seed,
                                 std::uint64_t run_index,
                                 const std::atomic<bool>* cancel = nullptr);

}  // namespace ltsg::sim
