// SPDX-License-Identifier: MIT
// SPEC §5's promise as a property over missions in no scenario file: under the nominal plant no
// executed step violates a constraint unless an earlier update flagged "no verified shift".
// Random orbits (e 0 .. 0.7, perigee 300 .. 2500 km altitude), both approach sides, starts 3 to
// 60 km away with radial and cross-track offsets; the TSG on every orbit, the L-TSG with the
// shipped models on their own orbits. LTSG_TEST_SCALE multiplies the number of cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <string>

#include "ltsg/astro/kepler.hpp"
#include "ltsg/common/random.hpp"
#include "ltsg/governor/hybrid_governor.hpp"
#include "ltsg/governor/shift_governor.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/learn/network_predictor.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/sim/dispersion.hpp"
#include "ltsg/sim/mission.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::sim {
namespace {

constexpr double kEarthRadius_km = 6378.137;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

int Cases(int n) { return testing::ScaledCases(n); }

struct Start {
  astro::OrbitalElements chief;
  constraints::ApproachSide side = constraints::ApproachSide::kMinusVbar;
  State relative = State::Zero();  // X_d(0) - X_c(0), ECI
  double distance_km = 0.0;
};

// A start d km from the Chief on the approach side: the point of the Chief's own orbit that far
// along the track, moved radially and across the track by up to `offset` d each, with its
// relative velocity perturbed by up to `kick` of its size per axis. Gentle starts (0.1, 0.02)
// dock; rough ones (0.25, 0.5) slosh, saturate and test the back-off and the flag.
Start DrawStart(Random& rng,
                const astro::OrbitalElements& chief,
                double mu_km3_s2,
                constraints::ApproachSide side,
                double offset = 0.1,
                double kick = 0.02) {
  Start s;
  s.chief = chief;
  s.side = side;
  s.distance_km = 3.0 + 57.0 * rng.Uniform();
  const astro::KeplerOrbit orbit(chief, mu_km3_s2);
  const State xc = orbit.StateAt(0.0);
  const double tau = constraints::SideSign(side) * s.distance_km / Velocity(xc).norm();
  const State xo = orbit.StateAt(tau);
  const Vector3 radial = Position(xc).normalized();
  const Vector3 normal = Position(xc).cross(Velocity(xc)).normalized();
  s.relative = xo - xc;
  s.relative.head<3>() += s.distance_km * offset * (2.0 * rng.Uniform() - 1.0) * radial +
                          s.distance_km * offset * (2.0 * rng.Uniform() - 1.0) * normal;
  const double dv = Velocity(s.relative).norm();
  for (int i = 3; i < 6; ++i) s.relative[i] += dv * kick * (2.0 * rng.Uniform() - 1.0);
  return s;
}

astro::OrbitalElements DrawOrbit(Random& rng) {
  astro::OrbitalElements o;
  o.e = 0.7 * rng.Uniform();
  const double perigee_km = kEarthRadius_km + 300.0 + 2200.0 * rng.Uniform();
  o.a_km = perigee_km / (1.0 - o.e);
  o.i_rad = std::numbers::pi * rng.Uniform();
  o.raan_rad = kTwoPi * rng.Uniform();
  o.argp_rad = kTwoPi * rng.Uniform();
  o.nu_rad = kTwoPi * rng.Uniform();
  return o;
}

struct Tally {
  int flown = 0, docked = 0, stalled = 0, flagged = 0, infeasible = 0, violated = 0;
  int unflagged_violations = 0;  // must stay 0
  void Print(const char* what) const {
    std::printf(
        "%s: %d flown, %d docked, %d stalled (no violation, not docked), %d flagged, "
        "%d violated after a flag, %d infeasible starts\n",
        what, flown, docked, stalled, flagged, violated, infeasible);
  }
};

// Judges one mission against the invariant and tallies it.
void Judge(const MissionResult& r, const std::string& label, Tally* t) {
  if (r.status == MissionStatus::kInfeasibleStart) {
    ++t->infeasible;
    return;
  }
  ++t->flown;
  if (r.flagged()) ++t->flagged;
  if (r.violations > 0) {
    ++t->violated;
    // Flagged strictly before the first violating step, by an update or a docked start.
    const bool warned = r.first_unverified_time_s && r.first_violation_time_s &&
                        *r.first_unverified_time_s < *r.first_violation_time_s;
    if (!warned) ++t->unflagged_violations;
    EXPECT_TRUE(warned) << label << ": " << r.message;
  } else if (r.success) {
    ++t->docked;
  } else {
    ++t->stalled;
  }
  EXPECT_NE(r.status, MissionStatus::kNonFinite) << label << ": " << r.message;
}

governor::ClosedLoopOptions OptionsFor(const config::Scenario& base,
                                       constraints::ApproachSide side) {
  governor::ClosedLoopOptions o = base.closed_loop;
  o.constraints.approach = side;
  return o;
}

// A predictor that proposes `first` once, then the shift in force for ever: with N1 out of reach
// the hybrid governor keeps that shift as long as its verification holds.
class HoldingPredictor final : public governor::ShiftPredictor {
 public:
  explicit HoldingPredictor(double first) : first_(first) {}
  void Reset() override { n_ = 0; }
  void Observe(double, const State&, const State&, double t_back_prev_s) override {
    prev_ = t_back_prev_s;
    ++n_;
  }
  governor::ShiftPrediction Predict() override { return {true, n_ == 1 ? first_ : prev_, 0}; }

 private:
  double first_;
  double prev_ = 0.0;
  int n_ = 0;
};

TEST(RuntimeAssurance, AShiftKeptPastItsVerifiedHorizonIsCaughtBeforeItsViolation) {
  // Found in a 100-run LEO campaign (seed 7, run 3): at t = 440 s the TSG accepted -2.337118 s,
  // feasible for one period from there but leaving the cone 5628 s later (a slow along-track
  // slosh). The paper's rule keeps such a shift unverified; here it is held on purpose.
  const config::Scenario& sc = testing::ShippedScenario("leo");
  const governor::ClosedLoopModel& model = testing::ShippedModel("leo");
  const governor::TerminalCertificate& cert = testing::ShippedCertificate("leo");
  const DispersedStart d = DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion, sc.tsg, 7, 3);
  ASSERT_TRUE(d.accepted);
  governor::TsgGovernor tsg(model, sc.tsg, &cert);
  MissionOptions mo = sc.mission;
  mo.duration_periods = 0.1;
  const MissionResult ref = RunMission(model, &tsg, d.deputy_eci, mo);
  const long k0 = 440;
  ASSERT_GT(ref.trajectory.size(), static_cast<std::size_t>(k0));
  const State x0 = ref.trajectory[k0].deputy;
  const double held = ref.trajectory[k0].t_back_s;
  const int horizon = model.horizon_steps();
  ASSERT_TRUE(governor::PredictClosedLoop(model, k0, x0, held).feasible);
  const governor::PredictionResult two =
      governor::PredictClosedLoop(model, k0, x0, held, 2 * horizon);
  ASSERT_FALSE(two.feasible);
  ASSERT_GT(two.violation_step, horizon);  // the violation lies beyond the accepting horizon

  HoldingPredictor predictor(held);
  governor::HybridOptions o = run::HybridOptionsOf(sc);
  o.n1 = 1000000;
  o.extrapolate = false;
  governor::HybridGovernor gov(model, predictor, o, &cert);
  ASSERT_TRUE(gov.Initialize(k0, x0).feasible);
  ASSERT_EQ(gov.t_back_s(), held);
  State x = x0;
  std::optional<long> first_flag, first_change;
  for (long k = k0; k < k0 + 2 * horizon; ++k) {
    if (k > k0 && k % 10 == 0) {
      const governor::UpdateSummary u = gov.Update(k, x);
      if (u.unverified && !first_flag) first_flag = k;
      if (u.t_back_s != held && !first_change) first_change = k;
    }
    const bool ok =
        model.constraints().CheckState(model.ChiefAt(k), x) == constraints::Violation::kNone;
    ASSERT_TRUE(ok || (first_flag && *first_flag < k)) << "unflagged violation at step " << k;
    x = model.Propagate(x, model.Control(k, x, gov.t_back_s()));
  }
  // The failing extension was seen one horizon before the violation: flagged at the first update
  // whose horizon reached it (nothing else verified yet), and the shift changed (the fallback
  // bisection) long before the violation at k0 + two.violation_step.
  ASSERT_TRUE(first_flag.has_value());
  EXPECT_LE(*first_flag, k0 + two.violation_step - horizon + 10);
  ASSERT_TRUE(first_change.has_value());
  EXPECT_LT(*first_change, k0 + two.violation_step - horizon / 2);
}

TEST(RuntimeAssurance, TheTsgNeverViolatesUnflaggedOnRandomOrbitsFromEitherSide) {
  const config::Scenario& sc = testing::ShippedScenario("leo");  // controller, constraints, P_TSG
  Random rng(20261216, 0);
  Tally t;
  const int n = Cases(8);
  for (int c = 0; c < n; ++c) {
    const astro::OrbitalElements orbit = DrawOrbit(rng);
    const auto side =
        c % 2 == 0 ? constraints::ApproachSide::kMinusVbar : constraints::ApproachSide::kPlusVbar;
    const bool rough = c % 4 >= 2;
    const Start s = rough ? DrawStart(rng, orbit, sc.closed_loop.mu_km3_s2, side, 0.25, 0.5)
                          : DrawStart(rng, orbit, sc.closed_loop.mu_km3_s2, side);
    const governor::ClosedLoopModel model(orbit, OptionsFor(sc, side));
    const governor::TerminalCertificate cert(model, sc.certificate);
    governor::TsgGovernor gov(model, sc.tsg, &cert);
    MissionOptions mo = sc.mission;
    mo.record_trajectory = false;
    const MissionResult r = RunMission(model, &gov, model.ChiefAt(0) + s.relative, mo);
    char label[160];
    std::snprintf(label, sizeof label, "case %d: a %.0f km, e %.3f, %s, %.1f km%s", c, orbit.a_km,
                  orbit.e, side == constraints::ApproachSide::kPlusVbar ? "+vbar" : "-vbar",
                  s.distance_km, rough ? ", rough" : "");
    Judge(r, label, &t);
  }
  t.Print("TSG, random orbits");
  EXPECT_EQ(t.unflagged_violations, 0);
  EXPECT_GT(t.flown, n / 3);  // the draws are mostly feasible: the property is not vacuous
}

TEST(RuntimeAssurance, TheLtsgNeverViolatesUnflaggedWithTheShippedModelsFromRandomStarts) {
  for (const char* name : {"leo", "molniya"}) {
    const config::Scenario& sc = testing::ShippedScenario(name);
    const governor::ClosedLoopModel& model = testing::ShippedModel(name);
    const governor::TerminalCertificate& cert = testing::ShippedCertificate(name);
    const learn::PredictorModel pm =
        io::ReadModel(testing::SourcePath(std::string("models/") + name), &sc);
    Random rng(20261216, 1);
    Tally t;
    // Molniya missions are 8 times LEO's; under LTSG_TEST_SCALE = 0.1 (sanitizers) none is
    // flown here (the hybrid governor flies Molniya under them in InferenceDecisions).
    const bool leo = name == std::string("leo");
    const int n = leo ? Cases(6) : testing::ScaledCases(2, 0);
    if (n == 0) continue;
    for (int c = 0; c < n; ++c) {
      const Start s = c % 2 == 0 ? DrawStart(rng, sc.chief, sc.closed_loop.mu_km3_s2,
                                             constraints::ApproachSide::kMinusVbar)
                                 : DrawStart(rng, sc.chief, sc.closed_loop.mu_km3_s2,
                                             constraints::ApproachSide::kMinusVbar, 0.25, 0.5);
      learn::NetworkPredictor predictor(pm);
      governor::HybridGovernor gov(model, predictor, run::HybridOptionsOf(sc), &cert);
      MissionOptions mo = sc.mission;
      mo.record_trajectory = false;
      const MissionResult r = RunMission(model, &gov, model.ChiefAt(0) + s.relative, mo);
      Judge(r, std::string(name) + " case " + std::to_string(c), &t);
    }
    t.Print((std::string("L-TSG, ") + name + " orbit, random starts").c_str());
    EXPECT_EQ(t.unflagged_violations, 0) << name;
    EXPECT_GT(t.flown, 0) << name;
  }
}

}  // namespace
}  // namespace ltsg::sim
