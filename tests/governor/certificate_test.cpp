// SPDX-License-Identifier: MIT
#include "ltsg/governor/certificate.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "ltsg/common/random.hpp"
#include "ltsg/governor/prediction.hpp"
#include "ltsg/governor/shift_governor.hpp"
#include "ltsg/sim/dispersion.hpp"
#include "ltsg/sim/mission.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::governor {
namespace {

const TerminalCertificate& Certificate(const std::string& name) {
  return testing::ShippedCertificate(name);
}

TEST(Certificate, IsAvailableAndContractsOnEveryShippedScenario) {
  for (const char* name : {"leo", "molniya", "leo_strict_docking"}) {
    const CertificateSummary& s = Certificate(name).summary();
    EXPECT_TRUE(s.available) << name << ": " << s.message;
    EXPECT_LT(s.rho, 1.0) << name;
    EXPECT_GT(s.r_saturation, s.r_invariant_lo) << name;
    EXPECT_GT(Certificate(name).Radius(-1.0), 0.0) << name;
    EXPECT_GT(Certificate(name).Radius(0.0), 0.0) << name;
    EXPECT_EQ(Certificate(name).Radius(-1e6), 0.0) << name;  // beyond the shift table
  }
}

TEST(Certificate, UnsaturatedInsideTheTerminalSet) {
  // Every error on the boundary of the certified ellipsoid commands an unsaturated thrust.
  const auto& model = testing::ShippedModel("molniya");
  const TerminalCertificate& cert = Certificate("molniya");
  const double r = cert.Radius(-0.5);
  ASSERT_GT(r, 0.0);
  const Eigen::LLT<Matrix6> llt(cert.S());
  Random rng(2, 2);
  for (int i = 0; i < 2000; ++i) {
    State y;
    for (int k = 0; k < 6; ++k) y[k] = rng.Normal();
    y *= r / y.norm();
    const State e = llt.matrixU().solve(y);  // e' S e = r^2
    const int node = static_cast<int>(rng.Uniform() * model.gains().size());
    EXPECT_NEAR(cert.SquaredNorm(e), r * r, 1e-9 * r * r);
    EXPECT_LE((model.gains().NodeGain(node) * e).norm(),
              model.constraints().options().u_max_km_s2 * (1 + 1e-12));
  }
}

// LTSG_TEST_SCALE (default 1) shrinks the sample counts for the sanitizer pass, which runs the
// same code paths ~20x slower; the normal suite always runs the full 10,000 pairs.
double TestScale() {
  const char* s = std::getenv("LTSG_TEST_SCALE");
  return s != nullptr ? std::clamp(std::atof(s), 0.01, 1.0) : 1.0;
}

// No false acceptance: the certified verdict equals the full-horizon verdict on (state, shift)
// pairs drawn from real trajectories: nominal and dispersed, around the TSG's own shifts (where
// the verdict flips) and at random shifts.
int CompareVerdicts(const std::string& name,
                    const ClosedLoopModel& model,
                    const TerminalCertificate& cert,
                    int pairs,
                    std::uint64_t seed,
                    int* certified_out) {
  const auto& sc = testing::ShippedScenario(name);
  TsgOptions full = sc.tsg;
  full.verification = Verification::kFull;
  sim::MissionOptions mo = sc.mission;
  mo.duration_periods = 0.5;
  Random rng(seed, 99);
  pairs = static_cast<int>(pairs * TestScale());
  int compared = 0, disagreements = 0, certified = 0;
  for (std::uint64_t run = 0; compared < pairs; ++run) {
    State x0 = testing::NominalDeputy(name);
    if (run > 0) {
      const auto d =
          sim::DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion, sc.tsg, seed, run);
      if (!d.accepted) continue;
      x0 = d.deputy_eci;
    }
    TsgGovernor gov(model, full);
    const sim::MissionResult r = sim::RunMission(model, &gov, x0, mo);
    const int stride = std::max<int>(1, static_cast<int>(r.trajectory.size()) / 150);
    for (std::size_t k = 0; k < r.trajectory.size() && compared < pairs;
         k += static_cast<std::size_t>(stride)) {
      const auto& sample = r.trajectory[k];
      const double tb = sample.t_back_s;
      for (double s : {tb, tb * (1 - 0.5 * rng.Uniform()), tb * rng.Uniform(), 0.0,
                       tb * (1 + rng.Uniform()), -rng.Uniform() * 2.0 * std::max(1.0, -tb)}) {
        const long kk = static_cast<long>(k);
        const PredictionResult f = PredictClosedLoop(model, kk, sample.deputy, std::min(0.0, s));
        const PredictionResult c =
            PredictClosedLoop(model, kk, sample.deputy, std::min(0.0, s), &cert);
        ++compared;
        if (f.feasible != c.feasible) ++disagreements;
        if (c.certified) ++certified;
        if (!f.feasible) {
          EXPECT_EQ(f.steps, c.steps) << "rejections must be found identically";
        }
        // Condition 1: the thrust never saturates again after a certified stop.
        EXPECT_EQ(f.saturated_until, c.saturated_until) << name << " step " << k << " shift " << s;
        if (c.certified) {
          EXPECT_LE(c.saturated_until, c.steps);
        }
      }
    }
  }
  *certified_out = certified;
  std::printf("%s: %d pairs compared, %d certified early, %d disagreements\n", name.c_str(),
              compared, certified, disagreements);
  return disagreements;
}

TEST(Certificate, VerdictsEqualTheFullHorizonOnLeoTrajectories) {
  int certified = 0;
  EXPECT_EQ(CompareVerdicts("leo", testing::ShippedModel("leo"), Certificate("leo"), 4000, 21,
                            &certified),
            0);
  EXPECT_GT(certified, 200 * TestScale());  // the property is exercised, not vacuous
}

TEST(Certificate, VerdictsEqualTheFullHorizonOnStrictDockingTrajectories) {
  int certified = 0;
  EXPECT_EQ(CompareVerdicts("leo_strict_docking", testing::ShippedModel("leo_strict_docking"),
                            Certificate("leo_strict_docking"), 4000, 22, &certified),
            0);
  EXPECT_GT(certified, 200 * TestScale());
}

TEST(Certificate, VerdictsEqualTheFullHorizonOnMolniyaTrajectories) {
  int certified = 0;
  EXPECT_EQ(CompareVerdicts("molniya", testing::ShippedModel("molniya"), Certificate("molniya"),
                            2000, 23, &certified),
            0);
  EXPECT_GT(certified, 200 * TestScale());
}

TEST(Certificate, VerdictsEqualTheFullHorizonUnderTightenedConstraints) {
  // The fault campaigns' tightening: cone 1 deg narrower, a 1 m ball kept inside it, contact
  // radius 1 m smaller (sim::FaultOptions::Tightened).
  sim::FaultOptions f;
  f.tighten_cone_deg = 1.0;
  f.tighten_position_km = 1e-3;
  const auto& sc = testing::ShippedScenario("leo");
  const ClosedLoopModel model =
      testing::ShippedModel("leo").WithConstraints(f.Tightened(sc.closed_loop.constraints));
  const TerminalCertificate cert(model, sc.certificate);
  ASSERT_TRUE(cert.summary().available);
  EXPECT_LE(cert.Radius(-1.0), Certificate("leo").Radius(-1.0));  // the margin never adds radius
  int certified = 0;
  EXPECT_EQ(CompareVerdicts("leo", model, cert, 2000, 24, &certified), 0);
  // Not vacuous: 520 of 2004 pairs certify early at full scale; the sanitizer's tenth of the
  // pairs comes from the first trajectory's early, mostly saturated part (1 of 204).
  EXPECT_GT(certified, TestScale() < 1.0 ? 0.0 : 100.0);
}

TEST(Certificate, MissionsFlyTheSameTimeShiftsWithEitherVerification) {
  for (const char* name : {"leo", "molniya", "leo_strict_docking"}) {
    // Molniya under full verification is the longest mission of the suite: not flown under
    // LTSG_TEST_SCALE < 1 (the sanitizer pass; plain runs fly it).
    if (TestScale() < 1.0 && std::string(name) == "molniya") continue;
    const auto& model = testing::ShippedModel(name);
    TsgOptions full = testing::ShippedScenario(name).tsg, cert = full;
    full.verification = Verification::kFull;
    cert.verification = Verification::kCertified;
    TsgGovernor a(model, full), b(model, cert, &Certificate(name));
    const auto& mo = testing::ShippedScenario(name).mission;
    const sim::MissionResult ra = sim::RunMission(model, &a, testing::NominalDeputy(name), mo);
    const sim::MissionResult rb = sim::RunMission(model, &b, testing::NominalDeputy(name), mo);
    ASSERT_EQ(ra.updates.size(), rb.updates.size()) << name;
    for (std::size_t i = 0; i < ra.updates.size(); ++i)
      EXPECT_EQ(ra.updates[i].t_back_s, rb.updates[i].t_back_s) << name << " update " << i;
    EXPECT_EQ(ra.delta_v_km_s, rb.delta_v_km_s) << name;
    EXPECT_LT(rb.accepted_steps, ra.accepted_steps) << name;
    EXPECT_GT(rb.certified_predictions, 0) << name;
  }
}

TEST(Certificate, CertifiedVerificationNeedsACertificate) {
  TsgOptions o;
  o.verification = Verification::kCertified;
  EXPECT_THROW(TsgBisection(testing::ShippedModel("leo"), o, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace ltsg::governor
