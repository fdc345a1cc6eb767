// SPDX-License-Identifier: MIT
#include "ltsg/learn/eigen_net.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "learn/lstm_kernel_internal.hpp"
#include "ltsg/common/check.hpp"

namespace ltsg::learn {
namespace {

double Sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

}  // namespace

const char* ToString(Precision p) { return p == Precision::kSingle ? "single" : "double"; }

bool ParsePrecision(std::string_view name, Precision* out) {
  if (name == "double")
    *out = Precision::kDouble;
  else if (name == "single")
    *out = Precision::kSingle;
  else
    return false;
  return true;
}

struct EigenNet::Kernels {
  std::unique_ptr<internal::LstmPlan<double>> d;
  std::unique_ptr<internal::LstmPlan<float>> f;
};

EigenNet::EigenNet(const NetWeights& w, const InferenceOptions& options)
    : w_(w), options_(options) {
  // A set this CPU lacks falls back to the widest it has.
  while (!Supports(options_.isa))
    options_.isa = static_cast<InstructionSet>(static_cast<int>(options_.isa) - 1);
  const std::string e = w.Check();
  if (!e.empty()) ::ltsg::internal::ThrowInvalidArgument("EigenNet: " + e);
  bn_scale_ = w_.bn_weight.array() / (w_.bn_running_var.array() + w_.bn_eps).sqrt();
  bn_shift_ = w_.bn_bias.array() - w_.bn_running_mean.array() * bn_scale_.array();
  h_.resize(w_.hidden);
  c_.resize(w_.hidden);
  if (w_.architecture == Architecture::kMlp) {
    xn_.resize(static_cast<Eigen::Index>(w_.window) * w_.features);
  } else {
    kernels_ = std::make_unique<Kernels>();
    if (options_.precision == Precision::kSingle)
      kernels_->f =
          std::make_unique<internal::LstmPlan<float>>(w_, bn_scale_.data(), bn_shift_.data());
    else
      kernels_->d =
          std::make_unique<internal::LstmPlan<double>>(w_, bn_scale_.data(), bn_shift_.data());
  }
}

EigenNet::~EigenNet() = default;
EigenNet::EigenNet(EigenNet&&) noexcept = default;
EigenNet& EigenNet::operator=(EigenNet&&) noexcept = default;

double EigenNet::Forward(const double* x, int steps) {
  return w_.architecture == Architecture::kMlp ? ForwardMlp(x, steps) : ForwardLstm(x, steps);
}

double EigenNet::ForwardMlp(const double* x, int steps) {
  if (steps != w_.window) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index f = w_.features;
  for (int t = 0; t < steps; ++t) {
    const Eigen::Map<const Eigen::VectorXd> xt(x + static_cast<std::ptrdiff_t>(t) * f, f);
    xn_.segment(t * f, f) = xt.cwiseProduct(bn_scale_) + bn_shift_;
  }
  h_ = w_.l1_bias;
  h_.noalias() += w_.l1_weight * xn_;
  h_ = h_.cwiseMax(0.0);
  c_ = w_.l2_bias;
  c_.noalias() += w_.l2_weight * h_;
  c_ = c_.cwiseMax(0.0);
  return Sigmoid(w_.fc_weight.row(0).dot(c_) + w_.fc_bias);
}

double EigenNet::ForwardLstm(const double* x, int steps) {
  if (kernels_->f)
    internal::LstmForward(options_.isa, kernels_->f.get(), x, steps, h_.data());
  else
    internal::LstmForward(options_.isa, kernels_->d.get(), x, steps, h_.data());
  return Sigmoid(w_.fc_weight.row(0).dot(h_) + w_.fc_bias);
}

}  // namespace ltsg::learn
