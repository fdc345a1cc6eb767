// SPDX-License-Identifier: MIT
#include "ltsg/astro/frames.hpp"

#include <cmath>

#include "ltsg/common/check.hpp"

namespace ltsg::astro {

Matrix3 VnbRotationFromEci(const State& chief) {
  const Vector3 r = Position(chief);
  const Vector3 v = Velocity(chief);
  LTSG_CHECK_ARG(v.norm() > 0.0, "chief velocity must be non-zero");
  const Vector3 x = v.normalized();
  const Vector3 y_raw = r.cross(x);
  LTSG_CHECK_ARG(y_raw.norm() > 0.0, "chief position and velocity must not be parallel");
  const Vector3 y = y_raw.normalized();
  const Vector3 z = x.cross(y);
  Matrix3 vnb_R_eci;
  vnb_R_eci.row(0) = x.transpose();
  vnb_R_eci.row(1) = y.transpose();
  vnb_R_eci.row(2) = z.transpose();
  return vnb_R_eci;
}

State RelativeStateVnb(const State& chief, const State& x) {
  const Matrix3 vnb_R_eci = VnbRotationFromEci(chief);
  State rel;
  rel.head<3>() = vnb_R_eci * (Position(x) - Position(chief));
  rel.tail<3>() = vnb_R_eci * (Velocity(x) - Velocity(chief));
  return rel;
}

namespace {

// Rate of the VNB frame: the velocity direction turns at v x a / |v|^2 (two-body a).
Vector3 VnbRate(const State& chief, double mu_km3_s2) {
  const Vector3 r = Position(chief);
  const Vector3 v = Velocity(chief);
  const Vector3 a = (-mu_km3_s2 / (r.squaredNorm() * r.norm())) * r;
  return v.cross(a) / v.squaredNorm();
}

// x - chief in a frame of rows C turning at rate w (ECI): position, and velocity as seen in it.
State ToRotating(const Matrix3& C, const Vector3& w, const State& chief, const State& x) {
  const Vector3 rho = Position(x) - Position(chief);
  const Vector3 rho_dot = Velocity(x) - Velocity(chief) - w.cross(rho);
  State rel;
  rel.head<3>() = C * rho;
  rel.tail<3>() = C * rho_dot;
  return rel;
}

// The inverse of ToRotating.
State FromRotating(const Matrix3& C, const Vector3& w, const State& chief, const State& rel) {
  const Vector3 rho = C.transpose() * rel.head<3>();
  State x;
  x.head<3>() = Position(chief) + rho;
  x.tail<3>() = Velocity(chief) + C.transpose() * rel.tail<3>() + w.cross(rho);
  return x;
}

}  // namespace

State ToRotatingVnb(const State& chief, const State& x, double mu_km3_s2) {
  return ToRotating(VnbRotationFromEci(chief), VnbRate(chief, mu_km3_s2), chief, x);
}

State FromRotatingVnb(const State& chief, const State& rel, double mu_km3_s2) {
  return FromRotating(VnbRotationFromEci(chief), VnbRate(chief, mu_km3_s2), chief, rel);
}

Matrix3 LvlhRotationFromEci(const State& chief) {
  const Vector3 r = Position(chief);
  const Vector3 h = r.cross(Velocity(chief));
  LTSG_CHECK_ARG(r.norm() > 0.0 && h.norm() > 0.0,
                 "chief position and velocity must be non-zero and not parallel");
  const Vector3 x = r.normalized();
  const Vector3 z = h.normalized();
  Matrix3 lvlh_R_eci;
  lvlh_R_eci.row(0) = x.transpose();
  lvlh_R_eci.row(1) = z.cross(x).transpose();
  lvlh_R_eci.row(2) = z.transpose();
  return lvlh_R_eci;
}

namespace {

// Rate of the LVLH frame: r x v / |r|^2 (the radial direction's turn; exact for any motion
// whose orbit plane is fixed, as under two-body gravity).
Vector3 LvlhRate(const State& chief) {
  const Vector3 r = Position(chief);
  return r.cross(Velocity(chief)) / r.squaredNorm();
}

}  // namespace

State ToRotatingLvlh(const State& chief, const State& x) {
  return ToRotating(LvlhRotationFromEci(chief), LvlhRate(chief), chief, x);
}

State FromRotatingLvlh(const State& chief, const State& rel) {
  return FromRotating(LvlhRotationFromEci(chief), LvlhRate(chief), chief, rel);
}

double ArgumentOfLatitude(const State& x) {
  const Vector3 r = Position(x);
  const Vector3 h = r.cross(Velocity(x)).normalized();
  Vector3 node = Vector3::UnitZ().cross(h);
  if (node.norm() < 1e-12) node = Vector3::UnitX();  // equatorial: measure from the x axis
  node.normalize();
  return std::atan2(h.cross(node).dot(r), node.dot(r));
}

}  // namespace ltsg::astro
