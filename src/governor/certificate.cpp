// SPDX-License-Identifier: MIT
// Derivation and assumptions: docs/certificate.md.
#include "ltsg/governor/certificate.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "ltsg/astro/two_body.hpp"
#include "ltsg/common/check.hpp"
#include "ltsg/control/dare.hpp"
#include "ltsg/control/linearization.hpp"
#include "ltsg/control/zoh.hpp"

namespace ltsg::governor {
namespace {

// Central-difference steps for the Jacobian of the RK4 map: rounding ~1e-16 * 7e3 km / (2 h),
// truncation negligible (the map is nearly affine at these scales); errors < 1e-8, covered by
// rho_margin.
constexpr double kFdPosition_km = 1e-3;
constexpr double kFdVelocity_km_s = 1e-4;
constexpr double kFdControl_km_s2 = 1e-4;
// ||D^2 a|| <= 24 mu / r^4 for a = -mu r / |r|^3 (triangle bound on its third-order tensor):
// the nonlinear remainder of one stage is <= 12 mu / r^4 |delta|^2.
constexpr double kGravityHessianHalf = 12.0;
// Slack on the stage-deviation bound (stage deviations grow by ~|G| dt^2 ~ 1e-6 per stage).
constexpr double kStageSlack = 1.1;
// Slack on extrema sampled at the ephemeris nodes (speed, acceleration, turn rate, jerk).
constexpr double kExtremaSlack = 1.1;

Matrix6 SolveNodeDare(const ClosedLoopModel& model, int node) {
  const auto& g = model.gains().options();
  const control::DiscreteSystem d =
      control::DiscretizeZoh(control::LinearizeTwoBody(Position(model.ephemeris().NodeState(node)),
                                                       model.options().mu_km3_s2),
                             model.dt_s());
  Matrix6 S;
  GainMatrix K;
  const Matrix6 Q = g.q_diag.asDiagonal();
  const Matrix3 R = g.r_diag.asDiagonal();
  const control::DareSummary s = control::SolveDare(d.A_d, d.B_d, Q, R, g.dare, &S, &K);
  if (!s.converged()) ::ltsg::internal::ThrowRuntimeError("certificate: DARE failed: " + s.message);
  return S;
}

// Jacobians of the model's own one-step map (RK4, ZOH) at state x with u = 0.
void StepJacobians(const ClosedLoopModel& model, const State& x, Matrix6* Jx, Matrix63* Ju) {
  for (int i = 0; i < 6; ++i) {
    const double h = i < 3 ? kFdPosition_km : kFdVelocity_km_s;
    State dx = State::Zero();
    dx[i] = h;
    Jx->col(i) =
        (model.Propagate(x + dx, Vector3::Zero()) - model.Propagate(x - dx, Vector3::Zero())) /
        (2.0 * h);
  }
  for (int i = 0; i < 3; ++i) {
    Vector3 du = Vector3::Zero();
    du[i] = kFdControl_km_s2;
    Ju->col(i) = (model.Propagate(x, du) - model.Propagate(x, -du)) / (2.0 * kFdControl_km_s2);
  }
}

double MaxEigenvalue(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m, Eigen::EigenvaluesOnly);
  return es.eigenvalues().maxCoeff();
}

// max over nodes of the S-induced norm of J_x - beta J_u K (S = L L'). beta < 1 is the
// direction-preserving saturation u = beta(e) (-K e) seen as a scaling of the gain.
double ContractionFactor(const ClosedLoopModel& model,
                         const Matrix6& S,
                         const std::vector<Matrix6>& jx,
                         const std::vector<Matrix63>& ju,
                         double beta = 1.0) {
  const Eigen::LLT<Matrix6> llt(S);
  const Matrix6 L = llt.matrixL();
  const Matrix6 Lt = L.transpose();
  const Matrix6 Lt_inv = Lt.inverse();
  double rho = 0.0;
  for (int j = 0; j < model.ephemeris().size(); ++j) {
    const Matrix6 acl = jx[j] - beta * (ju[j] * model.gains().NodeGain(j));
    const Matrix6 m = Lt * acl * Lt_inv;
    rho = std::max(rho, std::sqrt(MaxEigenvalue(m.transpose() * m)));
  }
  return rho;
}

// The Chief's orbit over the table's nodes (step 1 of the construction): extremes widened by
// kExtremaSlack, and the perigee and apogee nodes.
struct OrbitExtrema {
  double r_min = std::numeric_limits<double>::infinity();
  double r_max = 0.0;
  double v_max = 0.0, a_max = 0.0, turn_max = 0.0, jerk_max = 0.0;
  int perigee = 0, apogee = 0;
};

// 1. Jacobians of the closed-loop step at every node, and the orbit's extremes.
OrbitExtrema ScanNodes(const ClosedLoopModel& model,
                       std::vector<Matrix6>* jx,
                       std::vector<Matrix63>* ju) {
  const astro::ChiefEphemeris& eph = model.ephemeris();
  const int n = eph.size();
  const double mu = model.options().mu_km3_s2;
  jx->assign(static_cast<std::size_t>(n), Matrix6::Zero());
  ju->assign(static_cast<std::size_t>(n), Matrix63::Zero());
  OrbitExtrema o;
  for (int j = 0; j < n; ++j) {
    const State x = eph.NodeState(j);
    StepJacobians(model, x, &(*jx)[j], &(*ju)[j]);
    const Vector3 r = Position(x), v = Velocity(x);
    const Vector3 a = astro::TwoBodyAcceleration(r, mu);
    const double rn = r.norm();
    if (rn < o.r_min) {
      o.r_min = rn;
      o.perigee = j;
    }
    if (rn > o.r_max) {
      o.r_max = rn;
      o.apogee = j;
    }
    o.v_max = std::max(o.v_max, v.norm());
    o.a_max = std::max(o.a_max, a.norm());
    o.turn_max = std::max(o.turn_max, v.cross(a).norm() / v.squaredNorm());
    o.jerk_max = std::max(o.jerk_max, (astro::GravityGradient(r, mu) * v).norm());
  }
  o.v_max *= kExtremaSlack;
  o.a_max *= kExtremaSlack;
  o.turn_max *= kExtremaSlack;
  o.jerk_max *= kExtremaSlack;
  return o;
}

// 2. Common Lyapunov matrix: the DARE solution at a few characteristic nodes; keep the one
//    whose worst-case contraction over the whole orbit is smallest. Fills rho, kappa_r,
//    kappa_v, sigma, kappa_u and r_saturation.
Matrix6 CommonLyapunov(const ClosedLoopModel& model,
                       const std::vector<Matrix6>& jx,
                       const std::vector<Matrix63>& ju,
                       const OrbitExtrema& o,
                       double rho_margin,
                       CertificateSummary* summary) {
  const int n = model.ephemeris().size();
  Matrix6 best = Matrix6::Zero();
  summary->rho = std::numeric_limits<double>::infinity();
  for (int node : {0, o.perigee, o.apogee, n / 4, n / 2, 3 * n / 4}) {
    const Matrix6 S = SolveNodeDare(model, node);
    const double rho = ContractionFactor(model, S, jx, ju);
    if (rho < summary->rho) {
      summary->rho = rho;
      best = S;
    }
  }
  summary->rho += rho_margin;
  const Matrix6 S_inv = best.inverse();
  summary->kappa_r = std::sqrt(MaxEigenvalue(S_inv.topLeftCorner<3, 3>()));
  summary->kappa_v = std::sqrt(MaxEigenvalue(S_inv.bottomRightCorner<3, 3>()));
  summary->sigma = std::sqrt(MaxEigenvalue(best));
  for (int j = 0; j < n; ++j) {
    const GainMatrix& K = model.gains().NodeGain(j);
    const Matrix3 m = K * S_inv * K.transpose();
    summary->kappa_u = std::max(summary->kappa_u, std::sqrt(MaxEigenvalue(m)));
  }
  summary->r_saturation = model.constraints().options().u_max_km_s2 / summary->kappa_u;
  return best;
}

// 3. Per-step floor, km: one RK4 step from the tabulated virtual target against the table one
//    step later (RK4 truncation + Hermite interpolation), at mid-node phases where the
//    interpolation error peaks.
double StepFloor(const ClosedLoopModel& model) {
  const astro::ChiefEphemeris& eph = model.ephemeris();
  double floor = 0.0;
  for (int j = 0; j < eph.size(); ++j) {
    const double t = (j + 0.5) * eph.step_s();
    const State xv = eph.StateAt(t);
    floor = std::max(floor,
                     (model.Propagate(xv, Vector3::Zero()) - eph.StateAt(t + model.dt_s())).norm());
  }
  return floor;
}

// 4. Invariance: rho r + sigma (floor + c2 (a r)^2) <= r, where a r bounds the stage deviation
//    from the virtual target and c2 the second-order remainder per step. Fills r_invariant_lo
//    and _hi; false (with the message) when no level is invariant.
bool InvariantLevels(const ClosedLoopModel& model, double r_min, CertificateSummary* s) {
  const double dt = model.dt_s();
  const double mu = model.options().mu_km3_s2;
  const double a_dev = kStageSlack * (s->kappa_r + dt * s->kappa_v + dt * dt * s->kappa_u);
  const double e_max = a_dev * s->r_saturation;
  const double r_low = r_min - e_max;
  const double c2 = (dt + dt * dt) * kGravityHessianHalf * mu / std::pow(r_low, 4);
  const double qa = s->sigma * c2 * a_dev * a_dev;
  const double qb = -(1.0 - s->rho);
  const double qc = s->sigma * s->floor_km;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (s->rho >= 1.0 || disc <= 0.0) {
    s->message = "no invariant Lyapunov level: rho = " + std::to_string(s->rho);
    return false;
  }
  s->r_invariant_lo = (-qb - std::sqrt(disc)) / (2.0 * qa);
  s->r_invariant_hi = (-qb + std::sqrt(disc)) / (2.0 * qa);
  // Guard against cancellation in the small root.
  s->r_invariant_lo = std::max(s->r_invariant_lo, qc / (-qb));
  return true;
}

// 5. Geometry of the tube around the shifted Chief orbit, tabulated over |s|.
struct TubeTable {
  double radius_at_zero = 0.0;
  double log_ratio = 0.0;
  std::vector<double> radius;  // radius_ of TerminalCertificate
};

TubeTable TabulateTube(const ClosedLoopModel& model,
                       const CertificateOptions& options,
                       const OrbitExtrema& o,
                       double kr,
                       double kv,
                       double r_cap,
                       double shift_sign) {
  TubeTable tube;
  const astro::ChiefEphemeris& eph = model.ephemeris();
  const auto& c = model.constraints().options();
  const double v_max = o.v_max, a_max = o.a_max, turn_max = o.turn_max, jerk_max = o.jerk_max;
  const double axis_sign = constraints::SideSign(c.approach);
  const double h3_scale = kv + c.g2_1_s * kr;
  const double tube_r_km = kr * r_cap;  // largest position deviation the tube can have
  const int n_phase = static_cast<int>(std::ceil(eph.period_s() / options.phase_step_s));
  const double dphase = eph.period_s() / n_phase;
  // Each cell [m_i, m_i * ratio] of |s| gets a radius valid for every shift in it and every
  // phase: each term is evaluated at the cell's midpoint and phase samples, then lowered by its
  // own Lipschitz bound over half the cell width (in s) and half the phase gap (in t).
  tube.radius_at_zero = std::max(0.0, (c.r_contact_km - v_max * options.min_shift_s) / kr);
  tube.log_ratio = std::log(options.shift_ratio);
  const int nodes = static_cast<int>(std::floor(
                        std::log(options.max_shift_s / options.min_shift_s) / tube.log_ratio)) +
                    1;
  tube.radius.resize(static_cast<std::size_t>(nodes));
  const double cos_a = std::cos(c.cone_half_angle_rad);
  // The Chief at each phase sample and its approach axis: the same for every shift cell.
  struct PhaseSample {
    Vector3 r, v, axis;
  };
  std::vector<PhaseSample> chief(static_cast<std::size_t>(n_phase));
  for (int p = 0; p < n_phase; ++p) {
    const State xc = eph.StateAt(p * dphase);
    chief[static_cast<std::size_t>(p)] = {Position(xc), Velocity(xc),
                                          axis_sign * Velocity(xc).normalized()};
  }
  for (int i = 0; i < nodes; ++i) {
    const double m_lo = options.min_shift_s * std::pow(options.shift_ratio, i);
    const double m_hi = m_lo * options.shift_ratio;
    const double s = shift_sign * (0.5 * (m_lo + m_hi));
    const double ds = 0.5 * (m_hi - m_lo);  // half width in s
    const double dp = 0.5 * dphase;         // half gap in phase
    // Lipschitz corrections (radius units) of each term over the cell and the phase gap.
    const double dock_corr = (v_max * ds + a_max * m_hi * dp) / kr;
    const double cone_corr = (v_max * ds + (2.0 * a_max + v_max * turn_max) * m_hi * dp) / kr;
    const double h3_corr =
        ((c.g2_1_s * v_max + a_max) * ds + (c.g2_1_s * a_max + jerk_max) * m_hi * dp) / h3_scale;
    const double reach = tube_r_km + v_max * ds + a_max * m_hi * dp;
    double worst = std::numeric_limits<double>::infinity();
    for (int p = 0; p < n_phase && worst > 0.0; ++p) {
      const PhaseSample& xc = chief[static_cast<std::size_t>(p)];
      const State xv = eph.StateAt(p * dphase + s);
      const Vector3 g = Position(xv) - xc.r;
      const Vector3 gv = Velocity(xv) - xc.v;
      const double gn = g.norm();
      const double dock = (c.r_contact_km - gn) / kr - dock_corr;
      double inside = -std::numeric_limits<double>::infinity();
      if (gn > 0.0) {
        const double cos_t = std::clamp(xc.axis.dot(g) / gn, -1.0, 1.0);
        if (cos_t > cos_a) {
          const double theta = std::acos(cos_t);
          // Distance to the cone's surface, less the verification's own margin (eroded cone).
          inside =
              (gn * std::sin(c.cone_half_angle_rad - theta) - c.cone_margin_km) / kr - cone_corr;
          if (gn - reach <= c.g1_km) {  // h3 may apply somewhere in the tube, cell or gap
            const double h3 = (c.g2_1_s * gn + c.g3_km_s - gv.norm()) / h3_scale - h3_corr;
            inside = std::min(inside, h3);
          }
        }
      }
      worst = std::min(worst, std::max(dock, inside));
    }
    tube.radius[static_cast<std::size_t>(i)] = std::max(0.0, worst);
  }
  return tube;
}

}  // namespace

void CertificateOptions::Validate() const {
  LTSG_CHECK_ARG(max_shift_s > 0.0 && std::isfinite(max_shift_s), "max_shift_s must be > 0");
  LTSG_CHECK_ARG(min_shift_s > 0.0 && min_shift_s < max_shift_s, "min_shift_s in (0, max_shift_s)");
  LTSG_CHECK_ARG(shift_ratio > 1.0 && std::isfinite(shift_ratio), "shift_ratio must be > 1");
  LTSG_CHECK_ARG(phase_step_s > 0.0 && std::isfinite(phase_step_s), "phase_step_s must be > 0");
  LTSG_CHECK_ARG(floor_safety >= 1.0, "floor_safety must be >= 1");
  LTSG_CHECK_ARG(rho_margin >= 0.0, "rho_margin must be >= 0");
  LTSG_CHECK_ARG(check_every_steps >= 1, "check_every_steps must be >= 1");
}

TerminalCertificate::TerminalCertificate(const ClosedLoopModel& model,
                                         const CertificateOptions& options)
    : options_(options) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::vector<Matrix6> jx;
  std::vector<Matrix63> ju;
  const OrbitExtrema orbit = ScanNodes(model, &jx, &ju);
  S_ = CommonLyapunov(model, jx, ju, orbit, options.rho_margin, &summary_);
  summary_.floor_km = options.floor_safety * StepFloor(model);
  if (!InvariantLevels(model, orbit.r_min, &summary_)) {
    summary_.available = false;
    summary_.build_time_s = elapsed_s();
    return;
  }
  r_cap_ = std::min(summary_.r_saturation, summary_.r_invariant_hi);
  shift_sign_ = model.shift_sign();  // the table covers shifts on the approach side
  TubeTable tube =
      TabulateTube(model, options, orbit, summary_.kappa_r, summary_.kappa_v, r_cap_, shift_sign_);
  radius_at_zero_ = tube.radius_at_zero;
  log_ratio_ = tube.log_ratio;
  radius_ = std::move(tube.radius);
  summary_.shift_nodes = static_cast<int>(radius_.size());
  summary_.available = true;
  summary_.message = "available";
  summary_.build_time_s = elapsed_s();
}

TerminalCertificate::TerminalCertificate(Tables t)
    : options_(t.options),
      summary_(std::move(t.summary)),
      S_(t.S),
      shift_sign_(t.shift_sign),
      r_cap_(t.r_cap),
      radius_at_zero_(t.radius_at_zero),
      log_ratio_(t.log_ratio),
      radius_(std::move(t.radius)) {
  options_.Validate();
  LTSG_CHECK_ARG(shift_sign_ == 1.0 || shift_sign_ == -1.0, "certificate: shift sign must be +-1");
  LTSG_CHECK_ARG(S_.allFinite() && std::isfinite(r_cap_) && r_cap_ >= 0.0 &&
                     std::isfinite(radius_at_zero_) && radius_at_zero_ >= 0.0,
                 "certificate: S and the radii must be finite, radii >= 0");
  LTSG_CHECK_ARG(!summary_.available || (log_ratio_ > 0.0 && std::isfinite(log_ratio_)),
                 "certificate: log ratio must be > 0");
  for (const double r : radius_)
    LTSG_CHECK_ARG(std::isfinite(r) && r >= 0.0, "certificate: radii must be finite, >= 0");
  summary_.shift_nodes = static_cast<int>(radius_.size());
}

TerminalCertificate::Tables TerminalCertificate::tables() const {
  return {options_, summary_, S_, shift_sign_, r_cap_, radius_at_zero_, log_ratio_, radius_};
}

double TerminalCertificate::TableRadius(double t_back_s) const {
  const double m = shift_sign_ * t_back_s;  // |s| >= 0
  const double m0 = options_.min_shift_s;
  if (m < m0) return radius_at_zero_;  // cell [0, m0): the tube stays in the contact radius
  int i = static_cast<int>(std::floor(std::log(m / m0) / log_ratio_));
  // Rounding of log/pow at a cell boundary: step to the cell that really contains m.
  while (i > 0 && m < m0 * std::pow(options_.shift_ratio, i)) --i;
  while (i + 1 < static_cast<int>(radius_.size()) &&
         m >= m0 * std::pow(options_.shift_ratio, i + 1))
    ++i;
  if (i < 0 || i >= static_cast<int>(radius_.size())) return 0.0;  // beyond the table
  const double hi = m0 * std::pow(options_.shift_ratio, i + 1);
  if (m > hi) return 0.0;
  return radius_[static_cast<std::size_t>(i)];
}

double TerminalCertificate::Radius(double t_back_s) const {
  if (!summary_.available || !(shift_sign_ * t_back_s >= 0.0)) return 0.0;
  const double r = std::min(TableRadius(t_back_s), r_cap_);
  return r >= summary_.r_invariant_lo ? r : 0.0;
}

}  // namespace ltsg::governor
