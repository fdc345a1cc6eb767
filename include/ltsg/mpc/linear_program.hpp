// SPDX-License-Identifier: MIT
// The MPC plan as a linear program (docs/peers.md "Formulation") and its solution by COIN-OR
// CLP. The LP is plain data, so tests can hand it to an independent solver.
#pragma once

#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "ltsg/common/types.hpp"
#include "ltsg/sim/thrust_guidance.hpp"

namespace ltsg::mpc {

/// min obj . x  s.t.  row_lb <= A x <= row_ub,  col_lb <= x <= col_ub; A column-major (CSC).
/// kInf marks a missing bound.
struct LinearProgram {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  int cols = 0;
  int rows = 0;
  std::vector<int> start;  ///< cols + 1 offsets into index and value
  std::vector<int> index;  ///< row of each entry
  std::vector<double> value;
  std::vector<double> col_lb, col_ub, obj, row_lb, row_ub;
};

/// One plan's data: the relative state now and, for plan steps j = 0 .. N-1, the transition
/// x_{j+1} = Phi_j x_j + Gamma_j u_j (x = [p km; v km/s], u km/s^2) and the one to the step's
/// midpoint, x_{j+1/2} = Phi_half_j x_j + Gamma_half_j u_j; for the states x_1 .. x_N the
/// docking axis and the faces of the cone's inner pyramid, and the faces at each midpoint (the
/// flown path bulges from the chords between plan points by a dt^2 / 8; a midpoint quarters it).
struct PlanProblem {
  State x0;
  std::vector<Matrix6> phi;
  std::vector<Matrix63> gamma;
  std::vector<Matrix6> phi_half;
  std::vector<Matrix63> gamma_half;
  std::vector<Vector3> axis;                    ///< unit, at x_1 .. x_N
  std::vector<std::vector<Vector3>> faces;      ///< inward normals, at x_1 .. x_N
  std::vector<std::vector<Vector3>> mid_faces;  ///< inward normals, at x_{1/2} .. x_{N-1/2}
  // Set by MpcGuidance::ProblemAt from the constraints and MpcOptions (their one home).
  double sample_s = 0.0;
  double u_max_km_s2 = 0.0;
  double g2_1_s = 0.0;  ///< soft docking: |v| <= g2 |p| + g3
  double g3_km_s = 0.0;
  double contact_speed_km_s = 0.0;  ///< approach: |v| <= v0 + kappa (axis . p)
  double speed_gain_1_s = 0.0;
  double tracking_m_s_per_km = 0.0;
  double terminal_factor = 1.0;
  /// > 0: the relaxed plan. Each step's pyramid rows may be missed by a slack sigma_j >= 0 (km,
  /// one column per step after the others, priced at this, m/s per km), and its speed rows
  /// bound the speed of a point sigma_j farther along the axis; 0: the hard plan.
  double relax_m_s_per_km = 0.0;
  int steps() const { return static_cast<int>(phi.size()); }
};

/// Columns per plan step: u+ (3), u- (3) in units of u_max, then p_{j+1} (3, km) and
/// v_{j+1} (3, m/s). Rows per step: 6 dynamics, the faces at x_{j+1} and at the midpoint,
/// 6 soft-docking, 6 approach-speed.
constexpr int kColsPerStep = 12;
int RowsPerStep(int faces);

/// Builds the LP of a plan (with p.relax_m_s_per_km > 0, kColsPerStep x N + N columns). Throws
/// std::invalid_argument when the sizes disagree.
LinearProgram BuildPlanLp(const PlanProblem& p);

/// The first input of a solution x of BuildPlanLp's LP (or of the columns of any of its steps),
/// km/s^2, clamped to the thrust box.
Vector3 FirstInput(std::span<const double> x, double u_max_km_s2);

struct LpResult {
  using Status = sim::GuidanceUpdate::Solve;  ///< the guidance reports it as it is
  Status status = Status::kFailed;
  double objective = 0.0;
  long iterations = 0;
  std::vector<double> x;  ///< column values (valid when optimal)
};

/// A CLP simplex that keeps its basis between solves of LPs of one shape (warm start: the
/// previous basis shifted by one plan step, see Solve). Not copyable; one per guidance.
class LpSolver {
 public:
  explicit LpSolver(int max_iterations);
  LpSolver(const LpSolver&) = delete;
  LpSolver& operator=(const LpSolver&) = delete;
  ~LpSolver();
  /// Solves `lp` by the dual simplex. With warm, starts from the last optimal basis moved
  /// `shift_cols` columns and `shift_rows` rows towards the front (a receding horizon drops
  /// its first step); otherwise from CLP's crash basis.
  LpResult Solve(const LinearProgram& lp, bool warm, int shift_cols = 0, int shift_rows = 0);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ltsg::mpc
