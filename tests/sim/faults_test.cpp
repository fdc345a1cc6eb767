// SPDX-License-Identifier: MIT
#include "ltsg/sim/faults.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ltsg/astro/frames.hpp"
#include "ltsg/astro/kepler.hpp"
#include "ltsg/common/random.hpp"
#include "ltsg/constraints/constraint_set.hpp"
#include "ltsg/sim/mission.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::sim {
namespace {

constexpr double kMu = 398600.4418;

TEST(J2, AccelerationMatchesTheClosedFormOnTheAxisAndTheEquator) {
  const astro::J2Gravity g;
  const double r = 7000.0;
  const double k = 1.5 * g.j2 * kMu * g.radius_km * g.radius_km / std::pow(r, 4);
  const Vector3 pole = astro::J2Acceleration(Vector3(0, 0, r), g);
  EXPECT_NEAR(pole.z(), -kMu / (r * r) + 2.0 * k, 1e-18);  // (3 - 5) on the axis
  const Vector3 eq = astro::J2Acceleration(Vector3(r, 0, 0), g);
  EXPECT_NEAR(eq.x(), -kMu / (r * r) - k, 1e-18);
  EXPECT_NEAR(eq.y(), 0.0, 1e-20);
  const astro::J2Gravity none{kMu, 0.0, g.radius_km};
  const Vector3 p(-5197.5, -1478.5, -4128.4);
  EXPECT_EQ(astro::J2Acceleration(p, none), astro::TwoBodyAcceleration(p, kMu));
}

TEST(J2, NodeRegressesAtTheSecularRateAndHzIsConserved) {
  // ISS-like orbit over 10 periods: dRAAN/dt = -1.5 n J2 (R/p)^2 cos i.
  const astro::OrbitalElements el{6778.0, 0.001, 51.6 * std::numbers::pi / 180.0, 0.3, 0.2, 0.0};
  const astro::KeplerOrbit orbit(el, kMu);
  State x = orbit.StateAt(0.0);
  const astro::J2Gravity g;
  auto raan = [](const State& s) {
    const Vector3 h = Position(s).cross(Velocity(s));
    return std::atan2(h.x(), -h.y());
  };
  const double hz0 = Position(x).cross(Velocity(x)).z();
  const double period = orbit.period_s();
  const int steps = static_cast<int>(std::round(10 * period));
  for (int i = 0; i < steps; ++i) x = astro::PropagateZohJ2(x, Vector3::Zero(), 1.0, 1, g);
  const double n = std::sqrt(kMu / std::pow(el.a_km, 3));
  const double p = el.a_km * (1 - el.e * el.e);
  const double rate = -1.5 * n * g.j2 * std::pow(g.radius_km / p, 2) * std::cos(el.i_rad);
  const double drift = raan(x) - raan(orbit.StateAt(0.0));
  EXPECT_NEAR(drift / (rate * steps), 1.0, 0.03) << drift;
  EXPECT_NEAR(Position(x).cross(Velocity(x)).z() / hz0, 1.0, 1e-9);  // axisymmetric field
}

TEST(Faults, RotatingVnbMapRoundTripsAndKeepsTheConeGeometry) {
  const auto& model = testing::ShippedModel("leo");
  const State a = model.ChiefAt(0);
  const State b = model.ChiefAt(1234);
  const State x = testing::NominalDeputy("leo");
  const State back = astro::FromRotatingVnb(a, astro::ToRotatingVnb(a, x, kMu), kMu);
  EXPECT_LT((back - x).norm(), 1e-9);
  const State moved = astro::FromRotatingVnb(b, astro::ToRotatingVnb(a, x, kMu), kMu);
  EXPECT_NEAR((Position(moved) - Position(b)).norm(), (Position(x) - Position(a)).norm(), 1e-9);
  const double cos_a = std::cos(model.options().constraints.cone_half_angle_rad);
  const auto side = model.options().constraints.approach;
  EXPECT_NEAR(constraints::LosConeValue(Velocity(b), Position(moved) - Position(b), side, cos_a),
              constraints::LosConeValue(Velocity(a), Position(x) - Position(a), side, cos_a),
              1e-12);
}

TEST(Faults, AnchorStepFindsTheModelStepOfAChiefState) {
  const auto& model = testing::ShippedModel("molniya");
  EXPECT_EQ(AnchorStep(model, model.ChiefAt(20000), 19950), 20000);
  EXPECT_EQ(AnchorStep(model, model.ChiefAt(777), 800), 777);
  EXPECT_EQ(AnchorStep(model, model.ChiefAt(5), 5), 5);
}

TEST(Faults, SteadyStateFilterAveragesTheNoiseDown) {
  const double sp = 1e-3, sv = 1e-6, sa = 1e-6;
  const Eigen::Matrix2d L = SteadyStateNavGain(1.0, sp, sv, sa);
  EXPECT_GT(L(0, 0), 0.0);
  EXPECT_LT(L(0, 0), 1.0);
  EXPECT_GT(L(1, 1), 0.0);
  EXPECT_LT(L(1, 1), 1.0);
  // A double integrator driven by white acceleration of sigma sa, measured with (sp, sv).
  Random rng(7, 0);
  double p = 0, v = 0, ep = 0, ev = 0, sum2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double a = sa * rng.Normal();
    p += v + 0.5 * a;
    v += a;
    const double pp = ep + ev, pv = ev;  // prior (no control)
    const double rp = p + sp * rng.Normal() - pp, rv = v + sv * rng.Normal() - pv;
    ep = pp + L(0, 0) * rp + L(0, 1) * rv;
    ev = pv + L(1, 0) * rp + L(1, 1) * rv;
    if (k > 1000) sum2 += (ep - p) * (ep - p);
  }
  EXPECT_LT(std::sqrt(sum2 / (n - 1001)), 0.3 * sp);
}

TEST(Faults, OptionsAreValidated) {
  FaultOptions f;
  EXPECT_FALSE(f.PlantFaulty());
  f.actuation_delay_steps = 2;
  EXPECT_THROW(f.Validate(), std::invalid_argument);
  f = FaultOptions();
  f.nav_position_sigma_km = std::nan("");
  EXPECT_THROW(f.Validate(), std::invalid_argument);
  f = FaultOptions();
  f.tighten_cone_deg = 25.0;
  EXPECT_THROW(f.Tightened(testing::ShippedModel("leo").options().constraints),
               std::invalid_argument);
}

MissionResult FlyLeo(const FaultOptions& f) {
  const auto& sc = testing::ShippedScenario("leo");
  const auto& nominal = testing::ShippedModel("leo");
  const governor::ClosedLoopModel model =
      f.Tightens() ? nominal.WithConstraints(f.Tightened(sc.closed_loop.constraints)) : nominal;
  const governor::TerminalCertificate cert(model, sc.certificate);
  governor::TsgGovernor gov(model, sc.tsg, &cert);
  MissionOptions o = sc.mission;
  o.faults = f;
  o.fault_seed = 1;
  o.fault_stream = 0;
  o.judge_constraints = sc.closed_loop.constraints;
  o.record_trajectory = false;
  return RunMission(model, &gov, testing::NominalDeputy("leo"), o);
}

TEST(FaultPlant, AnInsignificantFaultFliesLikeTheNominalPlant) {
  // The separate true Chief/Deputy integration and the frame maps agree with the model plant.
  FaultOptions f;
  f.thrust_scale = 1.0 + 1e-12;
  const MissionResult faulty = FlyLeo(f);
  const MissionResult nominal = FlyLeo(FaultOptions());
  ASSERT_TRUE(faulty.success) << faulty.message;
  EXPECT_EQ(faulty.violations, 0);
  EXPECT_NEAR(faulty.delta_v_km_s, nominal.delta_v_km_s, 1e-3 * nominal.delta_v_km_s);
  EXPECT_NEAR(*faulty.dock_time_s, *nominal.dock_time_s, 20.0);
}

TEST(FaultPlant, OneStepDelayNeedsCompensation) {
  FaultOptions f;
  f.actuation_delay_steps = 1;
  const MissionResult compensated = FlyLeo(f);
  EXPECT_TRUE(compensated.success) << compensated.message;
  EXPECT_EQ(compensated.violations, 0);
  f.delay_compensation = false;
  const MissionResult raw = FlyLeo(f);
  EXPECT_FALSE(raw.success);
  EXPECT_GT(raw.violations, 0);
}

TEST(FaultPlant, TighteningKeepsTheCombinedFaultsFeasible) {
  // Issue #5's goal case on the nominal start: J2 + 1 deg misalignment + nav noise 1 m, 1 mm/s.
  FaultOptions f;
  f.j2 = true;
  f.thrust_misalignment_deg = 1.0;
  f.nav_position_sigma_km = 1e-3;
  f.nav_velocity_sigma_km_s = 1e-6;
  f.reanchor_every_s = 60.0;
  const MissionResult loose = FlyLeo(f);
  EXPECT_GT(loose.violations, 0);  // the TSG rides the cone: any mismatch crosses it
  f.tighten_cone_deg = 1.0;
  f.tighten_position_km = 1e-3;
  const MissionResult tight = FlyLeo(f);
  EXPECT_TRUE(tight.success) << tight.message;
  EXPECT_EQ(tight.violations, 0);
  EXPECT_LT(tight.max_h1, 0.0);
  EXPECT_EQ(tight.reanchors, static_cast<int>((tight.steps - 1) / 60));
  // Reproducibility across threads and the effect of the faults: CampaignTest.FaultCampaigns...
}

}  // namespace
}  // namespace ltsg::sim
