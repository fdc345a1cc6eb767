// SPDX-License-Identifier: MIT
// Certified early acceptance of a time shift (docs/certificate.md): a terminal-set
// argument that proves, part-way through a prediction, that the rest of the horizon satisfies
// every constraint, so that an accepted shift stops early too.
//
// Once the tracking error e = X_d - X_v is in the ellipsoid {e' S e <= r^2} of a common
// Lyapunov matrix S, with r small enough that (i) the DTLQ control is unsaturated there,
// (ii) the closed loop maps the ellipsoid into itself despite the nonlinear, integration and
// interpolation remainders, and (iii) a tube of that size around the virtual target keeps the
// LoS cone and the soft-docking bound (or stays inside the contact radius) at every phase,
// then no later step can violate a constraint.
#pragma once

#include <string>
#include <vector>

#include "ltsg/common/types.hpp"
#include "ltsg/governor/closed_loop_model.hpp"

namespace ltsg::governor {

struct CertificateOptions {
  /// Largest |t_back| covered by the shift table, s (> 0). Larger shifts get no certificate.
  double max_shift_s = 100.0;
  /// Smallest non-zero |t_back| node, s (> 0); below it the table bridges to s = 0.
  double min_shift_s = 1e-4;
  /// Ratio between consecutive |t_back| nodes (> 1). 1.02: ~700 nodes for 1e-4 .. 100 s.
  double shift_ratio = 1.02;
  /// Largest phase spacing of the geometry scan, s (> 0); Lipschitz terms cover the gaps.
  double phase_step_s = 2.0;
  /// Factor applied to the measured per-step floor (RK4 truncation + table interpolation).
  double floor_safety = 10.0;
  /// Added to the contraction factor for the variation of the closed loop between nodes.
  double rho_margin = 1e-6;
  /// The certificate is tested every this many steps (>= 1): cost vs. a later acceptance.
  int check_every_steps = 4;
  void Validate() const;
};

/// What was computed and why the certificate is or is not available.
struct CertificateSummary {
  bool available = false;
  std::string message;
  double rho = 1.0;             ///< max S-induced norm of the closed loop over the nodes (+ margin)
  double kappa_r = 0.0;         ///< max |e_r| (km) per unit S-norm
  double kappa_v = 0.0;         ///< max |e_v| (km/s) per unit S-norm
  double kappa_u = 0.0;         ///< max |K e| (km/s^2) per unit S-norm, over the nodes
  double sigma = 0.0;           ///< max S-norm per unit Euclidean norm
  double floor_km = 0.0;        ///< per-step absolute remainder bound used (Euclidean)
  double r_saturation = 0.0;    ///< S-norm radius where the control stays unsaturated
  double r_invariant_lo = 0.0;  ///< invariance holds for S-norm radii in [lo, hi]
  double r_invariant_hi = 0.0;
  int shift_nodes = 0;
  double build_time_s = 0.0;
};

/// The certificate of one scenario. Immutable after construction; share between threads.
class TerminalCertificate {
 public:
  /// Builds S, the contraction factor, the remainder bounds and the shift table. Cost: one
  /// Jacobian and a 6x6 eigenproblem per table node plus a phase scan per shift node (LEO
  /// ~0.2 s, Molniya ~1.6 s: docs/performance.md). Never throws for a scenario where no
  /// certificate exists: summary().available is false and Radius() returns 0 (predictions then
  /// run in full).
  TerminalCertificate(const ClosedLoopModel& model, const CertificateOptions& options);

  /// What the certificate computed: everything Radius() and SquaredNorm() read.
  struct Tables {
    CertificateOptions options;
    CertificateSummary summary;
    Matrix6 S = Matrix6::Zero();
    double shift_sign = -1.0;
    double r_cap = 0.0;
    double radius_at_zero = 0.0;
    double log_ratio = 0.0;
    std::vector<double> radius;
  };
  /// Rebuilds a certificate from tables() of one (a governor file, docs/flight.md). Throws
  /// std::invalid_argument when a value is out of range.
  explicit TerminalCertificate(Tables tables);
  Tables tables() const;

  /// Returns the S-norm radius r such that e' S e <= r^2 certifies every later step for shift
  /// t_back_s held; 0 when no certificate exists for this shift (or it is on the wrong side).
  double Radius(double t_back_s) const;

  /// Returns e' S e for a tracking error e = X_d - X_v (km, km/s). Allocates nothing.
  double SquaredNorm(const State& e) const { return e.dot(S_ * e); }

  const Matrix6& S() const { return S_; }
  const CertificateOptions& options() const { return options_; }
  const CertificateSummary& summary() const { return summary_; }

 private:
  double TableRadius(double t_back_s) const;

  CertificateOptions options_;
  CertificateSummary summary_;
  Matrix6 S_;
  double shift_sign_ = -1.0;     // ClosedLoopModel::shift_sign: the table's side of 0
  double r_cap_ = 0.0;           // min(r_saturation, r_invariant_hi)
  double radius_at_zero_ = 0.0;  // |s| < min_shift: tube inside the contact radius
  double log_ratio_ = 0.0;
  std::vector<double> radius_;  // valid on the cell |s| in [min_shift r^i, min_shift r^(i+1)]
};

}  // namespace ltsg::governor
