// SPDX-License-Identifier: MIT
// The only file that includes CLP (COIN-OR), so governor-only users never need it.
#include <ClpSimplex.hpp>
#include <CoinFinite.hpp>
#include <algorithm>
#include <cmath>

#include "ltsg/common/check.hpp"
#include "ltsg/mpc/linear_program.hpp"

namespace ltsg::mpc {

struct LpSolver::Impl {
  ClpSimplex clp;
  std::vector<unsigned char> basis;  // columns then rows, CLP's status codes
  int basis_cols = 0;
  int basis_rows = 0;
  std::vector<double> lb, ub, rlb, rub;  // bounds with CLP's infinity
};

namespace {

// CLP marks a missing bound with COIN_DBL_MAX.
void Finite(const std::vector<double>& in, std::vector<double>* out) {
  out->resize(in.size());
  for (std::size_t k = 0; k < in.size(); ++k)
    (*out)[k] = std::isinf(in[k]) ? std::copysign(COIN_DBL_MAX, in[k]) : in[k];
}

// The basis of the previous plan moved `shift` entries towards the front within [0, n); the
// last `shift` entries keep their own status (the new last step starts like the old one).
void ShiftInto(const unsigned char* from, int n, int shift, unsigned char* to) {
  for (int k = 0; k < n; ++k) to[k] = from[std::min(n - 1, k + shift)];
  for (int k = std::max(0, n - shift); k < n; ++k) to[k] = from[k];
}

}  // namespace

LpSolver::LpSolver(int max_iterations) : impl_(std::make_unique<Impl>()) {
  LTSG_CHECK_ARG(max_iterations >= 1, "max_iterations must be >= 1");
  impl_->clp.setLogLevel(0);
  impl_->clp.setMaximumIterations(max_iterations);
}

LpSolver::~LpSolver() = default;

LpResult LpSolver::Solve(const LinearProgram& lp, bool warm, int shift_cols, int shift_rows) {
  Impl& m = *impl_;
  Finite(lp.col_lb, &m.lb);
  Finite(lp.col_ub, &m.ub);
  Finite(lp.row_lb, &m.rlb);
  Finite(lp.row_ub, &m.rub);
  m.clp.loadProblem(lp.cols, lp.rows, lp.start.data(), lp.index.data(), lp.value.data(),
                    m.lb.data(), m.ub.data(), lp.obj.data(), m.rlb.data(), m.rub.data());
  const bool same_shape = m.basis_cols == lp.cols && m.basis_rows == lp.rows;
  if (warm && same_shape && !m.basis.empty()) {
    std::vector<unsigned char> start(m.basis.size());
    ShiftInto(m.basis.data(), lp.cols, shift_cols, start.data());
    ShiftInto(m.basis.data() + lp.cols, lp.rows, shift_rows, start.data() + lp.cols);
    m.clp.copyinStatus(start.data());
  }
  m.clp.dual();
  LpResult r;
  r.iterations = m.clp.numberIterations();
  if (m.clp.isProvenOptimal()) {
    r.status = LpResult::Status::kOptimal;
  } else if (m.clp.isProvenPrimalInfeasible()) {
    r.status = LpResult::Status::kInfeasible;
  } else if (m.clp.isIterationLimitReached()) {
    r.status = LpResult::Status::kIterationLimit;
  } else {
    r.status = LpResult::Status::kFailed;
  }
  if (r.status == LpResult::Status::kOptimal) {
    r.objective = m.clp.objectiveValue();
    const double* x = m.clp.getColSolution();
    r.x.assign(x, x + lp.cols);
    const unsigned char* s = m.clp.statusArray();
    m.basis.assign(s, s + lp.cols + lp.rows);
    m.basis_cols = lp.cols;
    m.basis_rows = lp.rows;
  }
  return r;
}

}  // namespace ltsg::mpc
