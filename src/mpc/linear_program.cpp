// SPDX-License-Identifier: MIT
#include "ltsg/mpc/linear_program.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ltsg/mpc/polytopes.hpp"

namespace ltsg::mpc {
namespace {

constexpr double kMetres = 1000.0;  // the LP's velocities are m/s, its positions km

std::size_t At(int i) { return static_cast<std::size_t>(i); }

struct Entry {
  int row;
  int col;
  double value;
};

// Sorts entries into the LP's column-major arrays (each (row, column) is entered once).
void Compress(std::vector<Entry>& e, LinearProgram* lp) {
  std::sort(e.begin(), e.end(), [](const Entry& a, const Entry& b) {
    return a.col != b.col ? a.col < b.col : a.row < b.row;
  });
  lp->start.assign(static_cast<std::size_t>(lp->cols) + 1, 0);
  lp->index.clear();
  lp->value.clear();
  for (const Entry& x : e) {
    if (x.value == 0.0) continue;
    lp->index.push_back(x.row);
    lp->value.push_back(x.value);
    ++lp->start[static_cast<std::size_t>(x.col) + 1];
  }
  for (int c = 0; c < lp->cols; ++c)
    lp->start[static_cast<std::size_t>(c) + 1] += lp->start[static_cast<std::size_t>(c)];
}

void CheckSizes(const PlanProblem& p) {
  const std::size_t n = p.phi.size();
  if (n < 1 || p.gamma.size() != n || p.axis.size() != n || p.faces.size() != n ||
      p.phi_half.size() != n || p.gamma_half.size() != n || p.mid_faces.size() != n)
    throw std::invalid_argument(
        "BuildPlanLp: phi, gamma, their halves, axis, faces and mid_faces need one entry per step");
  for (const auto* all : {&p.faces, &p.mid_faces})
    for (const auto& f : *all)
      if (f.size() != p.faces.front().size() || f.size() < 3)
        throw std::invalid_argument(
            "BuildPlanLp: every step needs the same number (>= 3) of faces");
}

}  // namespace

int RowsPerStep(int faces) { return 6 + 2 * faces + 12; }

LinearProgram BuildPlanLp(const PlanProblem& p) {
  CheckSizes(p);
  const int n = p.steps();
  const int faces = static_cast<int>(p.faces.front().size());
  const int rows_per = RowsPerStep(faces);
  LinearProgram lp;
  const bool relaxed = p.relax_m_s_per_km > 0.0;
  const int slack0 = kColsPerStep * n;  // the relaxed plan's slack columns, one per step
  lp.cols = kColsPerStep * n + (relaxed ? n : 0);
  lp.rows = rows_per * n;
  const double inf = LinearProgram::kInf;
  const double box = ThrustBoxHalfWidth(p.u_max_km_s2) / p.u_max_km_s2;
  lp.col_lb.assign(At(lp.cols), -inf);
  lp.col_ub.assign(At(lp.cols), inf);
  lp.obj.assign(At(lp.cols), 0.0);
  lp.row_lb.assign(At(lp.rows), -inf);
  lp.row_ub.assign(At(lp.rows), inf);
  std::vector<Entry> e;
  e.reserve(At(n) * (6 * 13 + 3 * faces + 12 * 4));

  Matrix6 scale = Matrix6::Identity();
  scale.bottomRightCorner<3, 3>() *= kMetres;
  const Matrix6 unscale = scale.inverse();
  const State x0 = scale * p.x0;
  const double sqrt3 = std::sqrt(3.0);
  const double fuel = p.u_max_km_s2 * p.sample_s * kMetres;  // m/s per unit of u+ or u-
  for (int j = 0; j < n; ++j) {
    const auto J = At(j);
    const int c = kColsPerStep * j;   // u+ c..c+2, u- c+3..c+5, p c+6..c+8, v c+9..c+11
    const int cp = c - kColsPerStep;  // the previous state's columns (j >= 1)
    const int r = rows_per * j;
    const Matrix6 m = scale * p.phi[J] * unscale;
    const Matrix63 g = scale * p.gamma[J] * p.u_max_km_s2;
    for (int i = 0; i < 6; ++i) {  // x_{j+1} - M x_j - G (u+ - u-) = 0
      e.push_back({r + i, c + 6 + i, 1.0});
      for (int l = 0; l < 3; ++l) {
        e.push_back({r + i, c + l, -g(i, l)});
        e.push_back({r + i, c + 3 + l, g(i, l)});
      }
      double rhs = 0.0;
      if (j == 0) {
        rhs = m.row(i).dot(x0);
      } else {
        for (int q = 0; q < 6; ++q) e.push_back({r + i, cp + 6 + q, -m(i, q)});
      }
      lp.row_lb[At(r + i)] = rhs;
      lp.row_ub[At(r + i)] = rhs;
    }
    for (int f = 0; f < faces; ++f) {  // n_f . p_{j+1} >= 0
      const Vector3& nf = p.faces[J][At(f)];
      for (int l = 0; l < 3; ++l) e.push_back({r + 6 + f, c + 6 + l, nf[l]});
      if (relaxed) e.push_back({r + 6 + f, slack0 + j, 1.0});
      lp.row_lb[At(r + 6 + f)] = 0.0;
    }
    // The midpoint: n_f . (Phi_half x_j + Gamma_half u_j)_p >= 0, x_j known for j = 0.
    const Eigen::Matrix<double, 3, 6> ph = p.phi_half[J].topRows<3>() * unscale;
    const Eigen::Matrix<double, 3, 3> gh = p.gamma_half[J].topRows<3>() * p.u_max_km_s2;
    for (int f = 0; f < faces; ++f) {
      const Vector3& nf = p.mid_faces[J][At(f)];
      const int row = r + 6 + faces + f;
      const Eigen::Matrix<double, 1, 6> on_x = nf.transpose() * ph;
      const Eigen::Matrix<double, 1, 3> on_u = nf.transpose() * gh;
      for (int l = 0; l < 3; ++l) {
        e.push_back({row, c + l, on_u[l]});
        e.push_back({row, c + 3 + l, -on_u[l]});
      }
      if (j == 0) {
        lp.row_lb[At(row)] = -on_x.dot(x0);
      } else {
        for (int q = 0; q < 6; ++q) e.push_back({row, cp + 6 + q, on_x[q]});
        lp.row_lb[At(row)] = 0.0;
      }
      if (relaxed) e.push_back({row, slack0 + j, 1.0});
    }
    if (relaxed) {
      lp.col_lb[At(slack0 + j)] = 0.0;
      lp.obj[At(slack0 + j)] = p.relax_m_s_per_km;
    }
    // sqrt(3) |v_i| <= v0 + gain (d . p): an inner approximation of |v| <= v0 + gain |p|
    // (|v| <= sqrt(3) max |v_i| and d . p <= |p|), for soft docking and the approach bound.
    const Vector3& d = p.axis[J];
    const double bounds[2][2] = {{p.g3_km_s, p.g2_1_s}, {p.contact_speed_km_s, p.speed_gain_1_s}};
    int row = r + 6 + 2 * faces;
    for (const auto& b : bounds) {
      for (int i = 0; i < 3; ++i) {
        for (const double sign : {1.0, -1.0}) {
          e.push_back({row, c + 9 + i, sign * sqrt3});
          for (int l = 0; l < 3; ++l) e.push_back({row, c + 6 + l, -kMetres * b[1] * d[l]});
          // relaxed: the bound of a point sigma_j farther along the axis
          if (relaxed) e.push_back({row, slack0 + j, -kMetres * b[1]});
          lp.row_ub[At(row)] = kMetres * b[0];
          ++row;
        }
      }
    }
    for (int l = 0; l < 6; ++l) {
      lp.col_lb[At(c + l)] = 0.0;
      lp.col_ub[At(c + l)] = box;
      lp.obj[At(c + l)] = fuel;
    }
    const double w = p.tracking_m_s_per_km * (j == n - 1 ? p.terminal_factor : 1.0);
    for (int l = 0; l < 3; ++l) lp.obj[At(c + 6 + l)] = w * d[l];
  }
  Compress(e, &lp);
  return lp;
}

Vector3 FirstInput(std::span<const double> x, double u_max_km_s2) {
  if (x.size() < At(kColsPerStep))
    throw std::invalid_argument("FirstInput: the solution has fewer columns than one step");
  const double box = ThrustBoxHalfWidth(u_max_km_s2);
  Vector3 u;
  for (int l = 0; l < 3; ++l) {
    const double w = x[At(l)] - x[At(3 + l)];
    u[l] = std::clamp(w * u_max_km_s2, -box, box);  // the LP's tolerance never leaves the box
  }
  return u;
}

}  // namespace ltsg::mpc
