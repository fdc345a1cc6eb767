// SPDX-License-Identifier: MIT
#include "ltsg/learn/trainer.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "learn/learn_fixtures.hpp"
#include "ltsg/common/errors.hpp"

namespace ltsg::learn {
namespace {

namespace fs = std::filesystem;

struct Small {
  TrajectoryTable table = testing::SmallLeoTable(FeatureSet::kPhysics, 10);
  PhaseLayout layout = testing::ShippedScenario("leo").phases;
  std::vector<int> train = TrajectoriesOfSplit(table, 0);
  std::vector<int> val = TrajectoriesOfSplit(table, 1);
  HyperParams hyper{8, 0.2, 64, 1e-2, 1.0};
};

const Small& Data() {
  static const Small s;
  return s;
}

TrainOptions Quick(int epochs) {
  TrainOptions o;
  o.max_epochs = epochs;
  o.patience = 50;
  o.seed = 5;
  return o;
}

bool SameWeights(const NetWeights& a, const NetWeights& b) {
  return a.weight_ih == b.weight_ih && a.weight_hh == b.weight_hh && a.bias_ih == b.bias_ih &&
         a.bias_hh == b.bias_hh && a.fc_weight == b.fc_weight && a.fc_bias == b.fc_bias &&
         a.bn_running_mean == b.bn_running_mean && a.bn_running_var == b.bn_running_var;
}

TEST(CustomLoss, PenalizesTheUnsafeSideOnly) {
  const std::vector<double> y{0.5, 0.5};
  EXPECT_DOUBLE_EQ(CustomLoss({0.6, 0.5}, y, 10.0, PenaltySide::kOver),
                   0.5 * 0.01 + 10.0 * 0.5 * 0.01);
  EXPECT_DOUBLE_EQ(CustomLoss({0.4, 0.5}, y, 10.0, PenaltySide::kOver), 0.5 * 0.01);
  EXPECT_DOUBLE_EQ(CustomLoss({0.4, 0.5}, y, 10.0, PenaltySide::kUnder),
                   0.5 * 0.01 + 10.0 * 0.5 * 0.01);
}

TEST(TrainPhase, IsBitReproducibleAndLearns) {
  const Small& d = Data();
  const TrainResult a = TrainPhase(d.table, d.layout, 1, d.hyper, d.train, d.val, Quick(6));
  const TrainResult b = TrainPhase(d.table, d.layout, 1, d.hyper, d.train, d.val, Quick(6));
  EXPECT_TRUE(SameWeights(a.model.weights, b.model.weights));
  EXPECT_EQ(a.validation_history, b.validation_history);
  ASSERT_EQ(a.validation_history.size(), 6u);
  EXPECT_LT(a.model.metrics.validation_loss, a.validation_history.front());
  EXPECT_EQ(a.model.metrics.validation_loss,
            *std::min_element(a.validation_history.begin(), a.validation_history.end()));
  // Normalization: min-max of the training labels.
  EXPECT_LT(a.model.label_min_s, a.model.label_max_s);
  EXPECT_LE(a.model.label_max_s, 0.0);
}

// A time allowance stops like early stopping, after a whole epoch, keeping the best so far: the
// same weights as a training of that many epochs.
TEST(TrainPhase, ATimeAllowanceStopsAfterAWholeEpochWithTheBestSoFar) {
  const Small& d = Data();
  TrainOptions o = Quick(6);
  o.max_epoch_seconds = 1e-9;  // every epoch takes longer: only the first runs
  const TrainResult cut = TrainPhase(d.table, d.layout, 1, d.hyper, d.train, d.val, o);
  EXPECT_TRUE(cut.out_of_time);
  EXPECT_EQ(cut.model.metrics.epochs_run, 1);
  const TrainResult one = TrainPhase(d.table, d.layout, 1, d.hyper, d.train, d.val, Quick(1));
  EXPECT_FALSE(one.out_of_time);
  EXPECT_TRUE(SameWeights(cut.model.weights, one.model.weights));
  o.max_epoch_seconds = 1e6;  // never reached
  const TrainResult all = TrainPhase(d.table, d.layout, 1, d.hyper, d.train, d.val, o);
  EXPECT_FALSE(all.out_of_time);
  EXPECT_EQ(all.model.metrics.epochs_run, 6);
  o.max_epoch_seconds = -1.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(TrainPhase, SinglePrecisionTrainsReproduciblyAndStoresDoubleWeights) {
  const Small& d = Data();
  TrainOptions o = Quick(6);
  o.precision = Precision::kSingle;
  const TrainResult a = TrainPhase(d.table, d.layout, 1, d.hyper, d.train, d.val, o);
  const TrainResult b = TrainPhase(d.table, d.layout, 1, d.hyper, d.train, d.val, o);
  EXPECT_TRUE(SameWeights(a.model.weights, b.model.weights));
  EXPECT_EQ(a.validation_history, b.validation_history);
  EXPECT_LT(a.model.metrics.validation_loss, a.validation_history.front());
  // The weights are floats held in double: each survives a round trip through float.
  for (Eigen::Index i = 0; i < a.model.weights.weight_hh.size(); ++i) {
    const double v = a.model.weights.weight_hh.data()[i];
    EXPECT_EQ(v, static_cast<double>(static_cast<float>(v)));
  }
  // A different network than the double-precision one.
  const TrainResult dbl = TrainPhase(d.table, d.layout, 1, d.hyper, d.train, d.val, Quick(6));
  EXPECT_FALSE(SameWeights(a.model.weights, dbl.model.weights));
}

TEST(TrainPhase, TheMlpAblationTrainsReproduciblyAndMatchesItsEigenPath) {
  const Small& d = Data();
  TrainOptions o = Quick(6);
  o.architecture = Architecture::kMlp;
  const TrainResult a = TrainPhase(d.table, d.layout, 2, d.hyper, d.train, d.val, o);
  const TrainResult b = TrainPhase(d.table, d.layout, 2, d.hyper, d.train, d.val, o);
  const NetWeights& w = a.model.weights;
  ASSERT_EQ(w.architecture, Architecture::kMlp);
  EXPECT_EQ(w.window, d.layout.phases[2].window);
  EXPECT_EQ(w.Check(), "");
  EXPECT_EQ(w.l1_weight, b.model.weights.l1_weight);
  EXPECT_EQ(w.l2_weight, b.model.weights.l2_weight);
  EXPECT_EQ(a.validation_history, b.validation_history);
  EXPECT_LT(a.model.metrics.validation_loss, a.validation_history.front());
  // The exported weights run the same in Eigen as in LibTorch.
  EigenNet eigen(w);
  const TorchNet torch(w);
  const int win = w.window;
  const std::vector<std::int64_t> ends = PhaseWindows(d.table, d.layout, 2, d.val);
  ASSERT_FALSE(ends.empty());
  for (std::size_t i = 0; i < ends.size(); i += 13) {
    const double* x = d.table.x.data() + (ends[i] - win + 1) * d.table.feature_count;
    EXPECT_NEAR(eigen.Forward(x, win), torch.Forward(x, win), 1e-9);
  }
  // The default network is still the paper's.
  const TrainResult lstm = TrainPhase(d.table, d.layout, 2, d.hyper, d.train, d.val, Quick(1));
  EXPECT_EQ(lstm.model.weights.architecture, Architecture::kLstm);
}

TEST(TrainPhase, ResumingFromACheckpointGivesTheUninterruptedResult) {
  const Small& d = Data();
  const fs::path ckpt =
      fs::temp_directory_path() / ("ltsg_trainer_test_" + std::to_string(::getpid()) + ".ckpt");
  fs::remove(ckpt);
  const TrainResult full = TrainPhase(d.table, d.layout, 2, d.hyper, d.train, d.val, Quick(5));
  TrainOptions o = Quick(5);
  o.checkpoint_path = ckpt.string();
  std::atomic<bool> cancel{false};
  o.cancel = &cancel;
  const TrainResult first =
      TrainPhase(d.table, d.layout, 2, d.hyper, d.train, d.val, o, [&](const EpochReport& r) {
        if (r.epoch == 2) cancel = true;
      });
  EXPECT_TRUE(first.interrupted);
  EXPECT_EQ(first.validation_history.size(), 2u);
  cancel = false;
  o.resume = true;
  double expected_seconds = first.epoch_seconds;
  const TrainResult resumed =
      TrainPhase(d.table, d.layout, 2, d.hyper, d.train, d.val, o,
                 [&](const EpochReport& r) { expected_seconds += r.seconds; });
  EXPECT_FALSE(resumed.interrupted);
  EXPECT_FALSE(full.resumed);
  EXPECT_TRUE(resumed.resumed);
  // The epoch time carries over: the interrupted run's two epochs plus the resumed three.
  EXPECT_GT(first.epoch_seconds, 0.0);
  EXPECT_DOUBLE_EQ(resumed.epoch_seconds, expected_seconds);
  EXPECT_EQ(resumed.validation_history, full.validation_history);
  EXPECT_TRUE(SameWeights(resumed.model.weights, full.model.weights));
  // A checkpoint of another training is refused: other hyperparameters or another network.
  HyperParams other = d.hyper;
  other.hidden = 4;
  EXPECT_THROW(TrainPhase(d.table, d.layout, 2, other, d.train, d.val, o), InputError);
  TrainOptions mlp = o;
  mlp.architecture = Architecture::kMlp;
  EXPECT_THROW(TrainPhase(d.table, d.layout, 2, d.hyper, d.train, d.val, mlp), InputError);
  // A flipped byte or a truncated file is refused before anything is loaded, naming the file.
  std::string bytes;
  {
    std::ifstream in(ckpt, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(bytes.size(), 1000u);
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);
  std::ofstream(ckpt, std::ios::binary | std::ios::trunc) << flipped;
  try {
    TrainPhase(d.table, d.layout, 2, d.hyper, d.train, d.val, o);
    ADD_FAILURE() << "a corrupt checkpoint was resumed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), ckpt.string());
    EXPECT_EQ(e.field(), "checksum");
  }
  std::ofstream(ckpt, std::ios::binary | std::ios::trunc) << bytes.substr(0, 50);
  EXPECT_THROW(TrainPhase(d.table, d.layout, 2, d.hyper, d.train, d.val, o), InputError);
  fs::remove(ckpt);
}

TEST(TrainPhase, EarlyStoppingKeepsTheBestEpoch) {
  const Small& d = Data();
  TrainOptions o = Quick(200);
  o.patience = 2;
  HyperParams h = d.hyper;
  h.learning_rate = 0.2;  // too large: validation loss stalls early
  const TrainResult r = TrainPhase(d.table, d.layout, 1, h, d.train, d.val, o);
  EXPECT_LT(r.validation_history.size(), 200u);
  EXPECT_EQ(r.model.metrics.best_epoch + 2, static_cast<int>(r.validation_history.size()));
}

TEST(CrossValidate, AveragesTheFoldsAndIsReproducible) {
  const Small& d = Data();
  std::vector<int> trajs = d.train;
  trajs.insert(trajs.end(), d.val.begin(), d.val.end());
  const CrossValidationResult a = CrossValidate(d.table, d.layout, 1, d.hyper, trajs, 2, Quick(2));
  const CrossValidationResult b = CrossValidate(d.table, d.layout, 1, d.hyper, trajs, 2, Quick(2));
  ASSERT_EQ(a.fold_validation_loss.size(), 2u);
  EXPECT_DOUBLE_EQ(a.mean_validation_loss,
                   0.5 * (a.fold_validation_loss[0] + a.fold_validation_loss[1]));
  EXPECT_EQ(a.fold_validation_loss, b.fold_validation_loss);
}

TEST(EvaluatePhase, ReportsErrorsInSeconds) {
  const Small& d = Data();
  TrainResult r = TrainPhase(d.table, d.layout, 1, d.hyper, d.train, d.val, Quick(3));
  const PhaseMetrics m = EvaluatePhase(d.table, d.layout, 1, r.model,
                                       TrajectoriesOfSplit(d.table, 2), PenaltySide::kOver);
  EXPECT_GT(m.test_windows, 0);
  EXPECT_GE(m.test_mse_s2, m.test_mae_s * m.test_mae_s - 1e-12);  // Jensen
  EXPECT_GE(m.test_unsafe_share, 0.0);
  EXPECT_LE(m.test_unsafe_share, 1.0);
}

}  // namespace
}  // namespace ltsg::learn
