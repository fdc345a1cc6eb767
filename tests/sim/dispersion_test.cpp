// SPDX-License-Identifier: MIT
#include "ltsg/sim/dispersion.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ltsg/astro/frames.hpp"
#include "ltsg/common/random.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::sim {
namespace {

TEST(Dispersion, SameSeedAndRunGiveTheSameStart) {
  const auto& model = testing::ShippedModel("molniya");
  const auto& sc = testing::ShippedScenario("molniya");
  const DispersedStart a = DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion, sc.tsg, 9, 4);
  const DispersedStart b = DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion, sc.tsg, 9, 4);
  const DispersedStart c = DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion, sc.tsg, 9, 5);
  ASSERT_TRUE(a.accepted);
  EXPECT_EQ(a.deputy_eci, b.deputy_eci);
  EXPECT_NE(a.deputy_eci, c.deputy_eci);
  EXPECT_EQ(a.draws, a.rejected + 1);
}

TEST(Dispersion, AcceptedStartsSatisfyTheFilter) {
  const auto& model = testing::ShippedModel("leo");
  const auto& sc = testing::ShippedScenario("leo");
  for (std::uint64_t run = 0; run < 10; ++run) {
    const DispersedStart d =
        DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion, sc.tsg, 3, run);
    ASSERT_TRUE(d.accepted);
    EXPECT_TRUE(SatisfiesConstraints(model, 0, d.deputy_eci));
    EXPECT_TRUE(d.initial_shift.feasible);
    EXPECT_TRUE(
        governor::PredictClosedLoop(model, 0, d.deputy_eci, d.initial_shift.t_back_s).feasible);
    // chief + rel - chief loses a few ulps of the 7000 km state.
    EXPECT_LT((d.relative_eci - (d.deputy_eci - model.ChiefAt(0))).norm(), 1e-11);
  }
}

TEST(Dispersion, UnfilteredDrawsHaveTheSpecMeanAndSpread) {
  // With the filter made inactive (huge cone), accepted = drawn; check mean and sigma.
  config::Scenario sc = testing::ShippedScenario("leo");
  DispersionOptions opts = sc.dispersion;
  const auto& model = testing::ShippedModel("leo");
  const int n = 400;
  const double s_p = opts.position_sigma_frac * sc.deputy_mean.dr_eci_km.norm();
  const double s_v = opts.velocity_sigma_frac * sc.deputy_mean.dv_eci_km_s.norm();
  // The library's draw without the feasibility filter; its deviation from the mean is the SPEC's
  // formula, bit for bit (the draw every campaign so far made).
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero(), sum2 = sum;
  State mean;
  mean << sc.deputy_mean.dr_eci_km, sc.deputy_mean.dv_eci_km_s;
  for (int i = 0; i < n; ++i) {
    Random rng(17, static_cast<std::uint64_t>(i)), same(17, static_cast<std::uint64_t>(i));
    const State drawn = DrawRelativeStart(model, 0, sc.deputy_mean, opts, rng);
    State spec = mean;
    for (int k = 0; k < 3; ++k) spec[k] += s_p * same.Normal();
    for (int k = 3; k < 6; ++k) spec[k] += s_v * same.Normal();
    ASSERT_EQ(drawn, spec) << i;
    const State rel = drawn - mean;
    sum += rel;
    sum2 += rel.cwiseProduct(rel);
  }
  for (int k = 0; k < 6; ++k) {
    const double sigma = k < 3 ? s_p : s_v;
    EXPECT_NEAR(sum[k] / n, 0.0, 5.0 * sigma / std::sqrt(n)) << k;
    EXPECT_NEAR(std::sqrt(sum2[k] / n), sigma, 5.0 * sigma / std::sqrt(2.0 * n)) << k;
  }
}

// Per-axis sigmas in the rotating VNB frame (beyond the SPEC): the draws, seen in that frame,
// are centred on the mean's VNB state with the sigmas asked for, axis by axis.
TEST(Dispersion, VnbSigmasAreThoseOfTheRotatingFrame) {
  const auto& sc = testing::ShippedScenario("molniya");
  const auto& model = testing::ShippedModel("molniya");
  DispersionOptions opts = sc.dispersion;
  opts.in_vnb = true;
  opts.position_sigma_vnb_km = Vector3(0.5, 0.05, 0.2);
  opts.velocity_sigma_vnb_km_s = Vector3(1e-4, 0.0, 3e-4);
  const double mu = model.options().mu_km3_s2;
  const State chief = model.ChiefAt(0);
  const State mean_vnb = astro::ToRotatingVnb(chief, NominalStart(model, 0, sc.deputy_mean), mu);
  const int n = 2000;
  State sum = State::Zero(), sum2 = State::Zero();
  for (int i = 0; i < n; ++i) {
    Random rng(5, static_cast<std::uint64_t>(i));
    const State rel = DrawRelativeStart(model, 0, sc.deputy_mean, opts, rng);
    const State d = astro::ToRotatingVnb(chief, chief + rel, mu) - mean_vnb;
    sum += d;
    sum2 += d.cwiseProduct(d);
  }
  State sigma;
  sigma << opts.position_sigma_vnb_km, opts.velocity_sigma_vnb_km_s;
  for (int k = 0; k < 6; ++k) {
    const double rounding = k < 3 ? 1e-9 : 1e-12;  // chief + rel - chief in a 7000 km state
    EXPECT_NEAR(sum[k] / n, 0.0, 5.0 * sigma[k] / std::sqrt(n) + rounding) << k;
    EXPECT_NEAR(std::sqrt(sum2[k] / n), sigma[k], 5.0 * sigma[k] / std::sqrt(2.0 * n) + rounding)
        << k;
  }
}

}  // namespace
}  // namespace ltsg::sim

namespace ltsg::sim {
namespace {

TEST(Dispersion, AcceptedDrawsHaveTheSpecMeanAndSpreadWithinSamplingError) {
  // Through the real filter: in LEO almost no draw is rejected, so the accepted set keeps the
  // SPEC distribution: mean = nominal, sigma_p = 0.1 |dr|, sigma_v = 0.01 |dv|.
  const auto& model = testing::ShippedModel("leo");
  const auto& sc = testing::ShippedScenario("leo");
  const int n = 200;
  const double s_p = 0.1 * sc.deputy_mean.dr_eci_km.norm();
  const double s_v = 0.01 * sc.deputy_mean.dv_eci_km_s.norm();
  State mean;
  mean << sc.deputy_mean.dr_eci_km, sc.deputy_mean.dv_eci_km_s;
  State sum = State::Zero(), sum2 = State::Zero();
  int rejected = 0;
  for (int i = 0; i < n; ++i) {
    const DispersedStart d = DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion, sc.tsg,
                                               2024, static_cast<std::uint64_t>(i));
    ASSERT_TRUE(d.accepted);
    rejected += d.rejected;
    const State dev = d.relative_eci - mean;
    sum += dev;
    sum2 += dev.cwiseProduct(dev);
  }
  for (int k = 0; k < 6; ++k) {
    const double sigma = k < 3 ? s_p : s_v;
    EXPECT_NEAR(sum[k] / n, 0.0, 4.0 * sigma / std::sqrt(n)) << k;
    EXPECT_NEAR(std::sqrt(sum2[k] / n), sigma, 4.0 * sigma / std::sqrt(2.0 * n)) << k;
  }
  EXPECT_LT(rejected, n / 10);
}

}  // namespace
}  // namespace ltsg::sim
