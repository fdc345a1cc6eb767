// SPDX-License-Identifier: MIT
#include "ltsg/astro/kepler.hpp"

#include <cmath>
#include <limits>

#include "ltsg/astro/constants.hpp"
#include "ltsg/common/check.hpp"

namespace ltsg::astro {
namespace {

constexpr int kMaxKeplerIterations = 100;

double WrapTwoPi(double angle_rad) {
  double a = std::fmod(angle_rad, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  return a;
}

}  // namespace

double SolveKeplerElliptic(double mean_anomaly_rad, double e) {
  LTSG_CHECK_ARG(e >= 0.0 && e < 1.0, "eccentricity must be in [0, 1)");
  LTSG_CHECK_ARG(std::isfinite(mean_anomaly_rad), "mean anomaly must be finite");
  // Reduce to M in [0, pi] by symmetry E(-M) = -E(M); then E - M = e sin E lies in [0, e].
  double m = WrapTwoPi(mean_anomaly_rad);
  const double turns = mean_anomaly_rad - m;
  const bool mirrored = m > kPi;
  if (mirrored) m = kTwoPi - m;
  double lo = m;
  double hi = std::min(m + e, kPi);
  // Danby's starting guess, clamped into the bracket.
  double ecc = std::clamp(m + 0.85 * e, lo, hi);
  for (int it = 0; it < kMaxKeplerIterations; ++it) {
    const double f = ecc - e * std::sin(ecc) - m;
    if (f > 0.0) {
      hi = ecc;
    } else {
      lo = ecc;
    }
    const double fp = 1.0 - e * std::cos(ecc);  // >= 1 - e > 0
    double next = ecc - f / fp;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    const double step = std::abs(next - ecc);
    ecc = next;
    if (step <= 4.0 * std::numeric_limits<double>::epsilon() * kPi || hi - lo <= 0.0) break;
  }
  if (mirrored) ecc = kTwoPi - ecc;
  return ecc + turns;
}

KeplerOrbit::KeplerOrbit(const OrbitalElements& elements, double mu_km3_s2)
    : elements_(elements), mu_(mu_km3_s2) {
  LTSG_CHECK_ARG(elements.a_km > 0.0 && std::isfinite(elements.a_km), "a_km must be > 0");
  LTSG_CHECK_ARG(elements.e >= 0.0 && elements.e < 1.0, "eccentricity must be in [0, 1)");
  LTSG_CHECK_ARG(mu_km3_s2 > 0.0, "mu must be > 0");
  n_rad_s_ = std::sqrt(mu_ / (elements.a_km * elements.a_km * elements.a_km));
  period_s_ = kTwoPi / n_rad_s_;
  m0_rad_ = EccentricToMeanAnomaly(TrueToEccentricAnomaly(elements.nu_rad, elements.e), elements.e);
  const double co = std::cos(elements.raan_rad), so = std::sin(elements.raan_rad);
  const double cw = std::cos(elements.argp_rad), sw = std::sin(elements.argp_rad);
  const double ci = std::cos(elements.i_rad), si = std::sin(elements.i_rad);
  eci_R_pqw_ << co * cw - so * sw * ci, -co * sw - so * cw * ci, so * si,  //
      so * cw + co * sw * ci, -so * sw + co * cw * ci, -co * si,           //
      sw * si, cw * si, ci;
}

double KeplerOrbit::MeanAnomalyAt(double t_s) const { return WrapTwoPi(m0_rad_ + n_rad_s_ * t_s); }

State KeplerOrbit::StateAt(double t_s) const {
  const double e = elements_.e;
  const double a = elements_.a_km;
  const double ecc = SolveKeplerElliptic(MeanAnomalyAt(t_s), e);
  const double ce = std::cos(ecc), se = std::sin(ecc);
  const double b = a * std::sqrt(1.0 - e * e);
  const double r = a * (1.0 - e * ce);
  const double edot = n_rad_s_ * a / r;
  const Vector3 r_pqw(a * (ce - e), b * se, 0.0);
  const Vector3 v_pqw(-a * se * edot, b * ce * edot, 0.0);
  State x;
  x.head<3>() = eci_R_pqw_ * r_pqw;
  x.tail<3>() = eci_R_pqw_ * v_pqw;
  return x;
}

}  // namespace ltsg::astro
