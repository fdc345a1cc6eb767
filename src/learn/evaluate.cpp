// SPDX-License-Identifier: MIT
#include <cmath>
#include <stdexcept>

#include "ltsg/learn/trainer.hpp"

namespace ltsg::learn {

PhaseMetrics EvaluatePhase(const TrajectoryTable& table,
                           const PhaseLayout& layout,
                           int phase,
                           const PhaseModel& model,
                           const std::vector<int>& test,
                           PenaltySide penalty) {
  PhaseMetrics m = model.metrics;
  const std::vector<std::int64_t> ends = PhaseWindows(table, layout, phase, test);
  m.test_windows = static_cast<long>(ends.size());
  if (ends.empty()) return m;
  EigenNet net(model.weights);
  const int w = model.spec.window;
  const std::int64_t f = table.feature_count;
  std::vector<double> y_hat, y;
  double se = 0.0, ae = 0.0;
  long unsafe = 0;
  for (std::int64_t j : ends) {
    const double yh = net.Forward(table.x.data() + (j - w + 1) * f, w);
    const std::size_t s = static_cast<std::size_t>(j);
    const double label = table.t_back_s[s];
    const double unit = table.LabelUnitAt(s);
    const double t_hat = model.Shift(yh, table.t_back_prev_s[s], unit);
    y_hat.push_back(yh);
    y.push_back(model.Normalize(model.Target(label, table.t_back_prev_s[s], unit)));
    se += (t_hat - label) * (t_hat - label);
    ae += std::abs(t_hat - label);
    // Closer to 0 than the label: a shift the verification will reject (SPEC §6).
    if (penalty == PenaltySide::kOver ? t_hat > label : t_hat < label) ++unsafe;
  }
  const double n = static_cast<double>(ends.size());
  m.test_mse_s2 = se / n;
  m.test_mae_s = ae / n;
  m.test_unsafe_share = static_cast<double>(unsafe) / n;
  m.test_loss = CustomLoss(y_hat, y, model.hyper.eta, penalty);
  return m;
}

}  // namespace ltsg::learn
