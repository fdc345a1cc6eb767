// SPDX-License-Identifier: MIT
// The Eigen network against LibTorch (parity <= 1e-9 in double), and safe loading.
#include "ltsg/learn/lstm_network.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "learn/learn_fixtures.hpp"
#include "ltsg/learn/trainer.hpp"

namespace ltsg::learn {
namespace {

constexpr double kParityTolerance = 1e-9;  // issue #6; observed ~1e-16

NetWeights RandomWeights(int f, int h, unsigned seed) {
  return testing::RandomNetWeights(f, h, seed, 0.5, 50.0, 0.1);
}

TEST(EigenNet, MatchesLibTorchOnRealTestWindows) {
  const TrajectoryTable t = testing::SmallLeoTable(FeatureSet::kPhysics, 6);
  for (int w : {1, 3, 100}) {
    const NetWeights weights = RandomWeights(t.feature_count, 16, static_cast<unsigned>(w));
    EigenNet eigen(weights);
    const TorchNet torch(weights);
    double worst = 0.0;
    int compared = 0;
    for (std::size_t j = static_cast<std::size_t>(w) - 1; j < t.samples(); j += 7) {
      const double* x = t.x.data() + (j + 1 - static_cast<std::size_t>(w)) *
                                         static_cast<std::size_t>(t.feature_count);
      worst = std::max(worst, std::abs(eigen.Forward(x, w) - torch.Forward(x, w)));
      ++compared;
    }
    EXPECT_GT(compared, 10);
    EXPECT_LE(worst, kParityTolerance) << "window " << w;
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
