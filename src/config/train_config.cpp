// SPDX-License-Identifier: MIT
#include "ltsg/config/train_config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <limits>
#include <set>

#include "config/toml_internal.hpp"
#include "ltsg/common/errors.hpp"

namespace ltsg::config {
namespace {

// Reads keys of one table, rejecting unknown ones.
class Table {
 public:
  Table(std::string file,
        std::string prefix,
        const toml::table* t,
        const std::set<std::string>& known)
      : file_(std::move(file)), prefix_(std::move(prefix)), t_(t) {
    if (t_ == nullptr) return;
    for (const auto& [k, v] : *t_) {
      if (!known.count(std::string(k.str())))
        throw InputError(file_, prefix_ + std::string(k.str()), "unknown key");
    }
  }
  double Num(const char* k, double def, double lo, double hi, bool lo_open = false) const {
    if (t_ == nullptr || !t_->contains(k)) return def;
    const auto* n = t_->get(k);
    std::optional<double> v = n->value<double>();
    if (!v || !(n->is_floating_point() || n->is_integer())) Bad(k, "expected a number");
    if (!std::isfinite(*v)) Bad(k, fmt::format("= {}: must be finite", *v));
    if ((lo_open ? *v <= lo : *v < lo) || *v > hi)
      Bad(k, fmt::format("= {}: must be in {}{}, {}]", *v, lo_open ? "(" : "[", lo, hi));
    return *v;
  }
  // Checked in 64 bits against the destination's range (an int unless said otherwise):
  // nothing is narrowed.
  long Int(const char* k, long def, long lo, long hi = std::numeric_limits<int>::max()) const {
    if (t_ == nullptr || !t_->contains(k)) return def;
    const auto* n = t_->get(k);
    if (!n->is_integer()) Bad(k, "expected an integer");
    const long v = static_cast<long>(*n->value<std::int64_t>());
    if (v < lo || v > hi) Bad(k, fmt::format("= {}: must be in [{}, {}]", v, lo, hi));
    return v;
  }
  std::string Str(const char* k, const std::string& def) const {
    if (t_ == nullptr || !t_->contains(k)) return def;
    const auto* n = t_->get(k);
    if (!n->is_string()) Bad(k, "expected a string");
    return *n->value<std::string>();
  }
  template <typename T>
  std::vector<T> List(const char* k, double lo, double hi, bool lo_open) const {
    if (t_ == nullptr || !t_->contains(k)) Bad(k, "missing");
    const toml::array* a = t_->get(k)->as_array();
    if (a == nullptr || a->empty()) Bad(k, "expected a non-empty array");
    std::vector<T> out;
    for (const auto& e : *a) {
      std::optional<double> v = e.value<double>();
      if (!v || !std::isfinite(*v)) Bad(k, "expected finite numbers");
      if constexpr (std::is_integral_v<T>) {
        if (!e.is_integer()) Bad(k, "expected integers");
      }
      if ((lo_open ? *v <= lo : *v < lo) || *v > hi) Bad(k, fmt::format("{} is out of range", *v));
      out.push_back(static_cast<T>(*v));
    }
    return out;
  }
  [[noreturn]] void Bad(const char* k, const std::string& why) const {
    throw InputError(file_, prefix_ + k, why);
  }

 private:
  std::string file_, prefix_;
  const toml::table* t_;
};

learn::HyperParams ReadHyper(const Table& t, const learn::HyperParams& d) {
  learn::HyperParams h;
  h.hidden = static_cast<int>(t.Int("hidden", d.hidden, 1));
  h.dropout = t.Num("dropout", d.dropout, 0.0, 0.99);
  h.batch = static_cast<int>(t.Int("batch", d.batch, 2));
  h.learning_rate = t.Num("learning_rate", d.learning_rate, 0.0, 1.0, true);
  h.eta = t.Num("eta", d.eta, 0.0, 1e6);
  return h;
}

}  // namespace

TrainConfig ParseTrainConfig(std::string_view text, const std::string& path) {
  TrainConfig c;
  c.source = path;
  const toml::table root = internal::ParseToml(text, path);
  const std::set<std::string> hyper_keys{"hidden", "dropout", "batch", "learning_rate", "eta"};
  const Table top(path, "", &root, {"training", "initial", "far", "near"});
  const Table tr(path, "training.", root["training"].as_table(),
                 {"features", "label", "architecture", "precision", "max_epochs", "patience",
                  "seed", "train_stride", "validation_stride", "folds", "verify_windows"});
  const std::string f = tr.Str("features", learn::ToString(c.features));
  if (!learn::ParseFeatureSet(f, &c.features))
    tr.Bad("features", "\"" + f + "\": expected \"physics\", \"raw_eci\" or \"orbit\"");
  const std::string label = tr.Str("label", "t_back");
  if (label == "t_back")
    c.label = learn::LabelKind::kTBack;
  else if (label == "increment")
    c.label = learn::LabelKind::kIncrement;
  else
    tr.Bad("label", "\"" + label + "\": expected \"t_back\" or \"increment\"");
  const std::string arch = tr.Str("architecture", learn::ToString(c.options.architecture));
  if (!learn::ParseArchitecture(arch, &c.options.architecture))
    tr.Bad("architecture", "\"" + arch + "\": expected \"lstm\" or \"mlp\"");
  const std::string precision = tr.Str("precision", learn::ToString(c.options.precision));
  if (!learn::ParsePrecision(precision, &c.options.precision))
    tr.Bad("precision", "\"" + precision + "\": expected \"double\" or \"single\"");
  c.options.max_epochs = static_cast<int>(tr.Int("max_epochs", c.options.max_epochs, 1));
  c.options.patience = static_cast<int>(tr.Int("patience", c.options.patience, 1));
  c.options.seed = static_cast<std::uint64_t>(
      tr.Int("seed", static_cast<long>(c.options.seed), 0, std::numeric_limits<long>::max()));
  c.options.train_stride = static_cast<int>(tr.Int("train_stride", c.options.train_stride, 1));
  c.options.validation_stride =
      static_cast<int>(tr.Int("validation_stride", c.options.validation_stride, 1));
  c.folds = static_cast<int>(tr.Int("folds", c.folds, 2));
  c.verify_windows = static_cast<int>(tr.Int("verify_windows", c.verify_windows, 0));
  const char* names[3] = {"initial", "far", "near"};
  for (int i = 0; i < 3; ++i) {
    const Table t(path, std::string(names[i]) + ".", root[names[i]].as_table(), hyper_keys);
    c.hyper[static_cast<std::size_t>(i)] = ReadHyper(t, c.hyper[static_cast<std::size_t>(i)]);
  }
  return c;
}

std::size_t HyperGrid::size() const {
  return hidden.size() * dropout.size() * batch.size() * learning_rate.size() * eta.size();
}

learn::HyperParams HyperGrid::At(std::size_t i) const {
  learn::HyperParams h;
  h.eta = eta[i % eta.size()];
  i /= eta.size();
  h.learning_rate = learning_rate[i % learning_rate.size()];
  i /= learning_rate.size();
  h.batch = batch[i % batch.size()];
  i /= batch.size();
  h.dropout = dropout[i % dropout.size()];
  i /= dropout.size();
  h.hidden = hidden[i % hidden.size()];
  return h;
}

HyperGrid ParseHyperGrid(std::string_view text, const std::string& path) {
  const toml::table root = internal::ParseToml(text, path);
  const Table t(path, "", &root, {"hidden", "dropout", "batch", "learning_rate", "eta"});
  HyperGrid g;
  g.source = path;
  g.hidden = t.List<int>("hidden", 1, 1e6, false);
  g.dropout = t.List<double>("dropout", 0, 0.99, false);
  g.batch = t.List<int>("batch", 2, 1e8, false);
  g.learning_rate = t.List<double>("learning_rate", 0, 1, true);
  g.eta = t.List<double>("eta", 0, 1e6, false);
  return g;
}

}  // namespace ltsg::config
