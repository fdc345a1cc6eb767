// SPDX-License-Identifier: MIT
// Every polytope of the MPC lies inside the true constraint set (docs/peers.md).
#include "ltsg/mpc/polytopes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "ltsg/constraints/constraint_set.hpp"

namespace ltsg::mpc {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A random point of the pyramid: a positive combination of its edges (the pyramid is their
// cone), found as the intersection of consecutive faces.
std::vector<Vector3> Edges(const std::vector<Vector3>& n) {
  std::vector<Vector3> e;
  for (std::size_t f = 0; f < n.size(); ++f) {
    const Vector3& a = n[(f + n.size() - 1) % n.size()];
    e.push_back(a.cross(n[f]).normalized());
  }
  return e;
}

TEST(InscribedPyramid, EveryPointOfThePyramidIsInsideTheCone) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  for (const int faces : {3, 4, 8, 16}) {
    for (const double half_deg : {5.0, 17.0, 20.0, 45.0}) {
      const Vector3 axis = Vector3(g(rng), g(rng), g(rng)).normalized();
      const Vector3 ref(g(rng), g(rng), g(rng));
      const std::vector<Vector3> n = InscribedPyramid(axis, ref, half_deg * kDeg, faces);
      ASSERT_EQ(n.size(), static_cast<std::size_t>(faces));
      for (const Vector3& nf : n) {
        EXPECT_NEAR(nf.norm(), 1.0, 1e-12);
        EXPECT_GT(nf.dot(axis), 0.0);  // the axis is inside every face
      }
      std::vector<Vector3> e = Edges(n);
      for (Vector3& edge : e) {
        if (edge.dot(axis) < 0.0) edge = -edge;
        // The edges lie on the cone: angle to the axis = the half-angle.
        EXPECT_NEAR(std::acos(std::clamp(edge.dot(axis), -1.0, 1.0)), half_deg * kDeg, 1e-9);
      }
      std::uniform_real_distribution<double> w(0.0, 1.0);
      const double cos_half = std::cos(half_deg * kDeg);
      for (int k = 0; k < 2000; ++k) {
        Vector3 p = Vector3::Zero();
        for (const Vector3& edge : e) p += w(rng) * edge;
        for (const Vector3& nf : n) ASSERT_GE(nf.dot(p), -1e-12);
        ASSERT_GE(axis.dot(p), cos_half * p.norm() * (1.0 - 1e-12));
      }
    }
  }
}

TEST(InscribedPyramid, PointsOutsideTheConeFailAFace) {
  // The converse used by the planner's safety: a face test never admits a point off the cone.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  const Vector3 axis(0.0, -1.0, 0.0);
  const std::vector<Vector3> n = InscribedPyramid(axis, Vector3(1.0, 0.0, 0.0), 20.0 * kDeg, 8);
  int outside = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vector3 p(g(rng), g(rng), g(rng));
    bool in = true;
    for (const Vector3& nf : n) in = in && nf.dot(p) >= 0.0;
    const bool in_cone = axis.dot(p) >= std::cos(20.0 * kDeg) * p.norm();
    if (in) {
      EXPECT_TRUE(in_cone) << p.transpose();
    }
    outside += in_cone ? 0 : 1;
  }
  EXPECT_GT(outside, 19000);  // the draw covers the outside
}

TEST(ThrustBox, CornersLieInsideTheBallAndPassTheExactCheck) {
  for (const double u_max : {5e-4, 1e-6, 3.0}) {
    const double w = ThrustBoxHalfWidth(u_max);
    constraints::ConstraintOptions o;
    o.u_max_km_s2 = u_max;
    const constraints::ConstraintSet cs(o);
    for (int c = 0; c < 8; ++c) {
      const Vector3 u((c & 1) ? w : -w, (c & 2) ? w : -w, (c & 4) ? w : -w);
      EXPECT_LT(u.norm(), u_max);
      EXPECT_TRUE(cs.ThrustOk(u));
    }
    EXPECT_GT(w * std::sqrt(3.0), u_max * (1.0 - 1e-8));  // and no smaller than it need be
  }
}

TEST(InscribedPyramid, RejectsBadArguments) {
  const Vector3 a(1.0, 0.0, 0.0);
  EXPECT_THROW(InscribedPyramid(a, Vector3(0.0, 1.0, 0.0), 0.3, 2), std::invalid_argument);
  EXPECT_THROW(InscribedPyramid(a, Vector3(0.0, 1.0, 0.0), 0.0, 8), std::invalid_argument);
  EXPECT_THROW(InscribedPyramid(a, Vector3(2.0, 0.0, 0.0), 0.3, 8), std::invalid_argument);
}

}  // namespace
}  // namespace ltsg::mpc
