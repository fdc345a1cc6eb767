// SPDX-License-Identifier: MIT
#include "ltsg/astro/orbital_elements.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "ltsg/astro/constants.hpp"
#include "ltsg/common/check.hpp"

namespace ltsg::astro {
namespace {

// Below these, the node or the periapsis is undefined and the usual convention applies.
constexpr double kSingularInclination_rad = 1e-11;
constexpr double kSingularEccentricity = 1e-11;

double WrapTwoPi(double angle_rad) {
  double a = std::fmod(angle_rad, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  return a;
}

// Angle of vector b from reference a, measured positive about axis n, in [0, 2 pi).
double AngleAbout(const Vector3& a, const Vector3& b, const Vector3& n) {
  return WrapTwoPi(std::atan2(n.dot(a.cross(b)), a.dot(b)));
}

}  // namespace

double TrueToEccentricAnomaly(double nu_rad, double e) {
  return 2.0 * std::atan2(std::sqrt(1.0 - e) * std::sin(0.5 * nu_rad),
                          std::sqrt(1.0 + e) * std::cos(0.5 * nu_rad));
}

double EccentricToTrueAnomaly(double ecc_rad, double e) {
  return 2.0 * std::atan2(std::sqrt(1.0 + e) * std::sin(0.5 * ecc_rad),
                          std::sqrt(1.0 - e) * std::cos(0.5 * ecc_rad));
}

double EccentricToMeanAnomaly(double ecc_rad, double e) { return ecc_rad - e * std::sin(ecc_rad); }

double OrbitalPeriod(double a_km, double mu_km3_s2) {
  return kTwoPi * std::sqrt(a_km * a_km * a_km / mu_km3_s2);
}

State ElementsToState(const OrbitalElements& el, double mu_km3_s2) {
  LTSG_CHECK_ARG(el.e >= 0.0 && el.e < 1.0, "eccentricity must be in [0, 1)");
  LTSG_CHECK_ARG(el.a_km > 0.0, "a_km must be > 0");
  const double p = el.a_km * (1.0 - el.e * el.e);
  const double cn = std::cos(el.nu_rad), sn = std::sin(el.nu_rad);
  const double r = p / (1.0 + el.e * cn);
  const double k = std::sqrt(mu_km3_s2 / p);
  const Vector3 r_pqw(r * cn, r * sn, 0.0);
  const Vector3 v_pqw(-k * sn, k * (el.e + cn), 0.0);
  const Matrix3 eci_R_pqw = (Eigen::AngleAxisd(el.raan_rad, Vector3::UnitZ()) *
                             Eigen::AngleAxisd(el.i_rad, Vector3::UnitX()) *
                             Eigen::AngleAxisd(el.argp_rad, Vector3::UnitZ()))
                                .toRotationMatrix();
  State x;
  x.head<3>() = eci_R_pqw * r_pqw;
  x.tail<3>() = eci_R_pqw * v_pqw;
  return x;
}

OrbitalElements StateToElements(const State& x, double mu_km3_s2) {
  LTSG_CHECK_ARG(x.allFinite(), "state must be finite");
  const Vector3 r = Position(x);
  const Vector3 v = Velocity(x);
  const double rn = r.norm();
  LTSG_CHECK_ARG(rn > 0.0, "position must be non-zero");
  const Vector3 h = r.cross(v);
  const double hn = h.norm();
  LTSG_CHECK_ARG(hn > 0.0, "angular momentum must be non-zero (rectilinear orbit)");
  const double energy = 0.5 * v.squaredNorm() - mu_km3_s2 / rn;
  LTSG_CHECK_ARG(energy < 0.0, "state is not on an elliptic orbit (energy >= 0)");

  OrbitalElements el;
  el.a_km = -mu_km3_s2 / (2.0 * energy);
  const Vector3 e_vec = v.cross(h) / mu_km3_s2 - r / rn;
  el.e = e_vec.norm();
  const Vector3 w_hat = h / hn;
  el.i_rad = std::acos(std::clamp(w_hat.z(), -1.0, 1.0));

  const Vector3 node = Vector3::UnitZ().cross(h);  // toward the ascending node
  const bool equatorial = node.norm() <= kSingularInclination_rad * hn;
  const bool circular = el.e < kSingularEccentricity;
  const Vector3 node_hat = equatorial ? Vector3::UnitX() : Vector3(node / node.norm());
  el.raan_rad = equatorial ? 0.0 : WrapTwoPi(std::atan2(node_hat.y(), node_hat.x()));
  if (circular) {
    el.e = 0.0;
    el.argp_rad = 0.0;
    el.nu_rad = AngleAbout(node_hat, r, w_hat);
  } else {
    el.argp_rad = AngleAbout(node_hat, e_vec, w_hat);
    el.nu_rad = AngleAbout(e_vec, r, w_hat);
  }
  return el;
}

}  // namespace ltsg::astro
