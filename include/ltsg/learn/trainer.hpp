// SPDX-License-Identifier: MIT
// Training of the phase models with LibTorch (paper §IV, SPEC §6): Adam on MSE + eta * MSReLU,
// early stopping on the validation loss with the best epoch kept, a checkpoint every epoch, and
// k-fold cross-validation grouped by trajectory. LibTorch stays behind this header.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ltsg/learn/predictor_model.hpp"
#include "ltsg/learn/training_set.hpp"

namespace ltsg::learn {

/// Which side of the label the MSReLU term penalizes (SPEC §6): the side closer to t_back = 0,
/// which is over-prediction of the normalized label when the Deputy approaches from behind.
enum class PenaltySide : std::uint8_t { kOver, kUnder };

struct TrainOptions {
  int max_epochs = 300;  ///< SPEC §6
  int patience = 15;     ///< epochs without a validation improvement before stopping
  std::uint64_t seed = 1;
  int threads = 1;  ///< LibTorch intra-op threads; 1 gives bit-reproducible training
  /// Use every stride-th training window per epoch (>= 1; 1 = all). Validation uses all.
  int train_stride = 1;
  /// Use every stride-th validation window (a fixed subset; >= 1; 1 = all).
  int validation_stride = 1;
  PenaltySide penalty = PenaltySide::kOver;
  LabelKind label = LabelKind::kTBack;  ///< what the network learns (t_back or the increment)
  Architecture architecture = Architecture::kLstm;  ///< the paper's LSTM or the MLP ablation
  /// Arithmetic of training (the weights are stored in double either way). SPEC §6 trains in
  /// double; single is LibTorch's default and faster (docs/learning.md measures both).
  Precision precision = Precision::kDouble;
  /// Wall-time allowance of the epochs, s (0 = none): no epoch starts when the epochs so far
  /// (resumed-from runs included) plus one of the mean length would pass it. The best epoch so
  /// far is kept, as with early stopping; the epoch count then depends on the machine's speed.
  double max_epoch_seconds = 0.0;
  std::string checkpoint_path;  ///< written atomically after every epoch; "" = none
  bool resume = false;          ///< continue from checkpoint_path if it exists
  /// The training data's identity (a dataset's content_sha256, or of a union): bound into the
  /// checkpoint, so that another dataset of the same size never resumes it. "" = unbound.
  std::string data_sha256;
  const std::atomic<bool>* cancel = nullptr;
  void Validate() const;
};

struct EpochReport {
  int epoch = 0;  ///< 1-based
  int max_epochs = 0;
  double train_loss = 0.0, validation_loss = 0.0, best_validation_loss = 0.0;
  int best_epoch = 0;
  double seconds = 0.0;
};

struct TrainResult {
  bool interrupted = false;  ///< cancelled; the checkpoint holds the last finished epoch
  PhaseModel model;          ///< the best epoch's weights, normalization and metrics (train/val)
  std::vector<double> train_history, validation_history;
  double epoch_seconds = 0.0;  ///< wall time of all epochs, those of resumed-from runs included
  bool resumed = false;        ///< continued from a checkpoint
  bool out_of_time = false;    ///< stopped by max_epoch_seconds
};

/// Trains phase `phase` of `layout` on the windows of `train` trajectories, stopping early on
/// those of `validation`. Throws std::invalid_argument when a split has no window.
TrainResult TrainPhase(const TrajectoryTable& table,
                       const PhaseLayout& layout,
                       int phase,
                       const HyperParams& hyper,
                       const std::vector<int>& train,
                       const std::vector<int>& validation,
                       const TrainOptions& options,
                       const std::function<void(const EpochReport&)>& progress = {});

/// Mean best validation loss over `folds` folds of `trajectories` (grouped by trajectory).
struct CrossValidationResult {
  double mean_validation_loss = 0.0;
  std::vector<double> fold_validation_loss;
  std::vector<int> fold_best_epoch;
  bool interrupted = false;
};
CrossValidationResult CrossValidate(const TrajectoryTable& table,
                                    const PhaseLayout& layout,
                                    int phase,
                                    const HyperParams& hyper,
                                    const std::vector<int>& trajectories,
                                    int folds,
                                    const TrainOptions& options);

/// Test-split metrics of a trained phase model, computed with the Eigen network.
PhaseMetrics EvaluatePhase(const TrajectoryTable& table,
                           const PhaseLayout& layout,
                           int phase,
                           const PhaseModel& model,
                           const std::vector<int>& test,
                           PenaltySide penalty);

/// The loss of SPEC §6 on normalized values: mean (y_hat - y)^2 + eta mean ReLU(+-(y_hat - y))^2.
double CustomLoss(const std::vector<double>& y_hat,
                  const std::vector<double>& y,
                  double eta,
                  PenaltySide penalty);

/// The LibTorch inference path for the same weights (parity reference of EigenNet). Loading
/// checks every parameter shape against the module first (LibTorch would accept wrong sizes).
class TorchNet {
 public:
  explicit TorchNet(const NetWeights& weights);
  ~TorchNet();
  TorchNet(TorchNet&&) noexcept;
  double Forward(const double* x, int steps) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// LibTorch's version string, for model.json.
std::string LibTorchVersion();

}  // namespace ltsg::learn
