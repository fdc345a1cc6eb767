// SPDX-License-Identifier: MIT
// The Eigen network against LibTorch on every instruction set this CPU has, in both precisions,
// and safe loading.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "learn/learn_fixtures.hpp"
#include "ltsg/learn/eigen_net.hpp"
#include "ltsg/learn/trainer.hpp"

namespace ltsg::learn {
namespace {

// SPEC §8: the double kernels match LibTorch to 1e-12 (measured: at most 2.2e-16, every path).
constexpr double kParityTolerance = 1e-12;
// The single-precision recurrence: float weights, states and activations, 24-bit mantissas
// accumulated over up to 100 steps; measured at most 1.03e-7 of the sigmoid output.
constexpr double kSingleParityTolerance = 1e-6;

std::vector<InstructionSet> Sets() {
  std::vector<InstructionSet> out;
  for (InstructionSet isa :
       {InstructionSet::kPortable, InstructionSet::kAvx2, InstructionSet::kAvx512})
    if (Supports(isa)) out.push_back(isa);
  return out;
}

NetWeights RandomWeights(int f, int h, unsigned seed) {
  return testing::RandomNetWeights(f, h, seed, 0.5, 50.0, 0.1);
}

TEST(EigenNet, MatchesLibTorchOnRealTestWindowsOnEveryPathAndPrecision) {
  const TrajectoryTable t = testing::SmallLeoTable(FeatureSet::kPhysics, 6);
  // h = 16 and 64 (the shipped Molniya size), and h = 13, whose 52 gates pad the register block.
  for (const auto& [w, h] : {std::pair{1, 16}, std::pair{3, 16}, std::pair{100, 16},
                             std::pair{3, 64}, std::pair{100, 64}, std::pair{7, 13}}) {
    const NetWeights weights =
        RandomWeights(t.feature_count, h, static_cast<unsigned>(w * 1000 + h));
    const TorchNet torch(weights);
    for (InstructionSet isa : Sets()) {
      for (Precision p : {Precision::kDouble, Precision::kSingle}) {
        EigenNet eigen(weights, {p, isa});
        ASSERT_EQ(eigen.isa(), isa);
        double worst = 0.0;
        int compared = 0;
        for (std::size_t j = static_cast<std::size_t>(w) - 1; j < t.samples(); j += 7) {
          const double* x = t.x.data() + (j + 1 - static_cast<std::size_t>(w)) *
                                             static_cast<std::size_t>(t.feature_count);
          const double a = eigen.Forward(x, w);
          worst = std::max(worst, std::abs(a - torch.Forward(x, w)));
          EXPECT_EQ(a, eigen.Forward(x, w));  // the same call gives the same bits
          ++compared;
        }
        EXPECT_GT(compared, 10);
        EXPECT_LE(worst, p == Precision::kDouble ? kParityTolerance : kSingleParityTolerance)
            << "w " << w << " h " << h << " " << ToString(isa) << " " << ToString(p);
        RecordProperty(std::string("worst_") + ToString(isa) + "_" + ToString(p) + "_w" +
                           std::to_string(w) + "_h" + std::to_string(h),
                       [&] {
                         char buf[32];
                         std::snprintf(buf, sizeof buf, "%.3e", worst);
                         return std::string(buf);
                       }());
      }
    }
  }
}

TEST(EigenNet, MlpMatchesLibTorchOnRealTestWindows) {
  const TrajectoryTable t = testing::SmallLeoTable(FeatureSet::kPhysics, 6);
  for (int w : {1, 3}) {
    const NetWeights weights =
        testing::RandomMlpWeights(t.feature_count, 16, w, static_cast<unsigned>(w), 0.5, 50.0, 0.1);
    EigenNet eigen(weights);
    const TorchNet torch(weights);
    double worst = 0.0;
    int compared = 0, positive = 0;
    for (std::size_t j = static_cast<std::size_t>(w) - 1; j < t.samples(); j += 7) {
      const double* x = t.x.data() + (j + 1 - static_cast<std::size_t>(w)) *
                                         static_cast<std::size_t>(t.feature_count);
      const double y = eigen.Forward(x, w);
      worst = std::max(worst, std::abs(y - torch.Forward(x, w)));
      positive += y != 0.5 ? 1 : 0;  // the ReLU layers do not all die
      ++compared;
    }
    EXPECT_GT(compared, 10);
    EXPECT_GT(positive, compared / 2);
    EXPECT_LE(worst, kParityTolerance) << "window " << w;
  }
}

TEST(EigenNet, MlpRejectsWrongShapesAndWindows) {
  NetWeights w = testing::RandomMlpWeights(9, 8, 2, 1, 0.5, 50.0);
  EXPECT_EQ(w.Check(), "");
  w.l1_weight = Eigen::MatrixXd::Zero(8, 9);  // one sample's worth, window 2
  EXPECT_EQ(w.Check(), "mlp.l1.weight: expected 8 x 18, got 8 x 9");
  EXPECT_THROW(EigenNet{w}, std::invalid_argument);
  EXPECT_THROW(TorchNet{w}, std::invalid_argument);
  w = testing::RandomMlpWeights(9, 8, 2, 1, 0.5, 50.0);
  w.window = 0;
  EXPECT_NE(w.Check().find("window"), std::string::npos);
  EigenNet net(testing::RandomMlpWeights(9, 8, 2, 1, 0.5, 50.0));
  const std::vector<double> x(9 * 3, 0.1);
  EXPECT_TRUE(std::isnan(net.Forward(x.data(), 3)));  // not its window
  EXPECT_FALSE(std::isnan(net.Forward(x.data(), 2)));
}

TEST(EigenNet, RejectsWrongShapesNamingTheParameter) {
  NetWeights w = RandomWeights(9, 8, 1);
  w.weight_hh = Eigen::MatrixXd::Zero(32, 7);
  EXPECT_EQ(w.Check(), "lstm.weight_hh_l0: expected 32 x 8, got 32 x 7");
  EXPECT_THROW(EigenNet{w}, std::invalid_argument);
  EXPECT_THROW(TorchNet{w}, std::invalid_argument);  // LibTorch alone would accept it
  w = RandomWeights(9, 8, 1);
  w.bn_running_var[2] = -1.0;
  EXPECT_NE(w.Check().find("running_var"), std::string::npos);
  w = RandomWeights(9, 8, 1);
  w.fc_weight(0, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(w.Check().find("fc.weight"), std::string::npos);
}

TEST(EigenNet, ForwardOutputIsInTheOpenUnitInterval) {
  EigenNet net(RandomWeights(9, 8, 3));
  const std::vector<double> x(9 * 5, 1e3);
  const double y = net.Forward(x.data(), 5);
  EXPECT_GT(y, 0.0);
  EXPECT_LT(y, 1.0);
}

}  // namespace
}  // namespace ltsg::learn
