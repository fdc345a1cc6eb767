// SPDX-License-Identifier: MIT
// The Eigen network against LibTorch (parity <= 1e-9 in double), and safe loading.
#include "ltsg/learn/lstm_network.hpp"

#include <gtest/gtest.h>


#include "learn/learn_fixtures.hpp"
#include "ltsg/learn/trainer.hpp"

namespace ltsg::learn {
namespace {

constexpr double kParityTolerance = 1e-9;  // issue #6; observed ~1e-16

LstmWeights RandomWeights(int f, int h, unsigned seed) {
  return testing::RandomLstmWeights(f, h, seed, 0.5, 50.0, 0.1);
}

TEST(EigenLstm, MatchesLibTorchOnRealTestWindows) {
  const TrajectoryTable t = testing::SmallLeoTable(FeatureSet::kPhysics, 6);
  for (int w : {1, 3, 100}) {
    const LstmWeights weights = RandomWeights(t.feature_count, 16, static_cast<unsigned>(w));
    EigenLstm eigen(weights);
    const TorchLstm torch(weights);
    double worst = 0.0;
    int compared = 0;
    for (std::size_t j = static_cast<std::size_t>(w) - 1; j < t.samples(); j += 7) {
      const double* x = t.x.data() + (j + 1 - static_cast<std::size_t>(w)) * static_cast<std::size_t>(t.feature_count);
      worst = std::max(worst, std::abs(eigen.Forward(x, w) - torch.Forward(x, w)));
      ++compared;
    }
    EXPECT_GT(compared, 10);
    EXPECT_LE(worst, kParityTolerance) << "window " << w;
  }
}

TEST(EigenLstm, RejectsWrongShapesNamingTheParameter) {
  LstmWeights w = RandomWeights(9, 8, 1);
  w.weight_hh = Eigen::MatrixXd::Zero(32, 7);
  EXPECT_EQ(w.Check(), "lstm.weight_hh_l0: expected 32 x 8, got 32 x 7");
  EXPECT_THROW(EigenLstm{w}, std::invalid_argument);
  EXPECT_THROW(TorchLstm{w}, std::invalid_argument);  // LibTorch alone would accept it
  w = RandomWeights(9, 8, 1);
  w.bn_running_var[2] = -1.0;
  EXPECT_NE(w.Check().find("running_var"), std::string::npos);
  w = RandomWeights(9, 8, 1);
  w.fc_weight(0, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(w.Check().find("fc.weight"), std::string::npos);
}

TEST(EigenLstm, ForwardOutputIsInTheOpenUnitInterval) {
  EigenLstm net(RandomWeights(9, 8, 3));
  const std::vector<double> x(9 * 5, 1e3);
  const double y = net.Forward(x.data(), 5);
  EXPECT_GT(y, 0.0);
  EXPECT_LT(y, 1.0);
}

}  // namespace
}  // namespace ltsg::learn
