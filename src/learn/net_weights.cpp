// SPDX-License-Identifier: MIT
#include "ltsg/learn/net_weights.hpp"

#include <cmath>
#include <string>

namespace ltsg::learn {
namespace {

template <typename M>
std::string CheckMatrix(const char* name, const M& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols)
    return std::string(name) + ": expected " + std::to_string(rows) + " x " + std::to_string(cols) +
           ", got " + std::to_string(m.rows()) + " x " + std::to_string(m.cols());
  if (!m.allFinite()) return std::string(name) + ": holds a NaN or infinite value";
  return "";
}

}  // namespace

const char* ToString(Architecture a) { return a == Architecture::kMlp ? "mlp" : "lstm"; }

bool ParseArchitecture(std::string_view name, Architecture* out) {
  if (name == "lstm")
    *out = Architecture::kLstm;
  else if (name == "mlp")
    *out = Architecture::kMlp;
  else
    return false;
  return true;
}

std::string NetWeights::Check() const {
  if (features < 1) return "features: expected >= 1, got " + std::to_string(features);
  if (hidden < 1) return "hidden: expected >= 1, got " + std::to_string(hidden);
  const bool mlp = architecture == Architecture::kMlp;
  if (mlp && window < 1) return "window: expected >= 1 for an MLP, got " + std::to_string(window);
  const Eigen::Index f = features, h = hidden, h4 = 4 * h;
  std::string e;
  auto check = [&](const char* name, const auto& m, Eigen::Index r, Eigen::Index c) {
    if (e.empty()) e = CheckMatrix(name, m, r, c);
  };
  check("bn.weight", bn_weight, f, 1);
  check("bn.bias", bn_bias, f, 1);
  check("bn.running_mean", bn_running_mean, f, 1);
  check("bn.running_var", bn_running_var, f, 1);
  if (mlp) {
    check("mlp.l1.weight", l1_weight, h, window * f);
    check("mlp.l1.bias", l1_bias, h, 1);
    check("mlp.l2.weight", l2_weight, h, h);
    check("mlp.l2.bias", l2_bias, h, 1);
  } else {
    check("lstm.weight_ih_l0", weight_ih, h4, f);
    check("lstm.weight_hh_l0", weight_hh, h4, h);
    check("lstm.bias_ih_l0", bias_ih, h4, 1);
    check("lstm.bias_hh_l0", bias_hh, h4, 1);
  }
  check("fc.weight", fc_weight, 1, h);
  if (!e.empty()) return e;
  if ((bn_running_var.array() <= 0.0).any()) return "bn.running_var: must be > 0";
  if (!std::isfinite(fc_bias)) return "fc.bias: not finite";
  if (!(bn_eps >= 0.0) || !std::isfinite(bn_eps)) return "bn.eps: must be finite and >= 0";
  return "";
}

}  // namespace ltsg::learn
