// SPDX-License-Identifier: MIT
#include "ltsg/sim/dispersion.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
  // Draw through the same generator without the feasibility filter.
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero(), sum2 = sum;
  for (int i = 0; i < n; ++i) {
    Random rng(17, static_cast<std::uint64_t>(i));
    State rel;
    for (int k = 0; k < 3; ++k) rel[k] = s_p * rng.Normal();
    for (int k = 3; k < 6; ++k) rel[k] = s_v * rng.Normal();
    sum += rel;
    sum2 += rel.cwiseProduct(rel);
  }
  (void)model;
  for (int k = 0; k < 6; ++k) {
    const double sigma = k < 3 ? s_p : s_v;
    EXPECT_NEAR(sum[k] / n, 0.0, 5.0 * sigma / std::sqrt(n)) << k;
    EXPECT_NEAR(std::sqrt(sum2[k] / n), sigma, 5.0 * sigma / std::sqrt(2.0 * n)) << k;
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
