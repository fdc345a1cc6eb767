// SPDX-License-Identifier: MIT
// Options of the fuel-optimal linear MPC peer (docs/peers.md), the scenario's [mpc] section.
// Units: km, s, km/s, km/s^2; degrees where a key says so.
#pragma once

namespace ltsg::mpc {

struct MpcOptions {
  /// Plan step, s: the plan's inputs are held this long and the plan is re-solved this often.
  /// An integer multiple of the control period. 30 s: the cone's axis turns <= 2.5 deg per step
  /// on both shipped orbits (docs/peers.md).
  double sample_s = 30.0;
  /// Plan steps (>= 2): 60 x 30 s = 1800 s, the last 10 km of an approach at the speed bound.
  int horizon = 60;
  /// Faces of the pyramid inscribed in the line-of-sight cone (>= 3).
  int cone_faces = 8;
  /// The pyramid's half-angle is the cone's less this, deg, less the axis's turn over one plan
  /// step (so the chord between two plan points stays in the cone of every instant between).
  double cone_margin_deg = 1.0;
  /// Weight of the distance along the docking axis, m/s of delta-V per km per plan step: the
  /// price of arriving later. The fuel term is sum |u_i| (1-norm) x sample_s, in m/s.
  double tracking_m_s_per_km = 0.2;
  /// The last plan step's distance weighs this many times more (>= 1).
  double terminal_factor = 10.0;
  /// Approach-speed bound |v_rel| <= contact_speed_km_s + speed_gain_1_s x (distance along the
  /// docking axis), km/s: contact at most this fast (the soft-contact bound is 0.01 km/s).
  double contact_speed_km_s = 0.001;
  double speed_gain_1_s = 0.005;
  /// An infeasible plan is solved again with its pyramid rows priced at this, m/s per km of
  /// the largest miss per step, instead of imposed (a start between the pyramid and the cone,
  /// docs/peers.md); 0: never, the update flies the fallback.
  double relax_m_s_per_km = 1e4;
  /// Simplex iterations per plan (>= 1); beyond, the update flies the fallback thrust.
  int max_iterations = 20000;
  /// Farther than this from the Chief, km, the linearized relative dynamics are flagged as
  /// outside their range (the plan is still flown).
  double max_range_km = 200.0;
  /// Throws std::invalid_argument naming the key for a value out of range.
  void Validate() const;
};

}  // namespace ltsg::mpc
