// SPDX-License-Identifier: MIT
// The only translation unit that includes LibTorch.
#include "ltsg/learn/trainer.hpp"

#include <torch/torch.h>
#include <torch/version.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "ltsg/common/errors.hpp"
#include "ltsg/common/random.hpp"
#include "ltsg/digest/sha256.hpp"

namespace ltsg::learn {
namespace {

namespace fs = std::filesystem;

// Checkpoints: "LTSGCKPT", the SHA-256 of the archive (64 hex characters), then the LibTorch
// archive; written to a temporary and renamed, verified before a resume reads a byte of it.
constexpr char kCheckpointMagic[] = "LTSGCKPT";
constexpr std::size_t kCheckpointHeader = 8 + 64;

void WriteCheckpoint(torch::serialize::OutputArchive& a, const fs::path& path) {
  std::ostringstream out;
  a.save_to(out);
  const std::string archive = out.str();
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << kCheckpointMagic << digest::Sha256Hex(archive) << archive;
    f.flush();
    if (!f) throw IoError(tmp.string() + ": cannot write the checkpoint");
  }
  fs::rename(tmp, path);
}

std::string ReadCheckpoint(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError(path.string() + ": cannot be opened for reading");
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (bytes.size() < kCheckpointHeader || bytes.compare(0, 8, kCheckpointMagic) != 0)
    throw InputError(path.string(), "",
                     "not an ltsg checkpoint with a checksum (truncated, foreign, or written by "
                     "an older ltsg): delete it to train this phase from its start");
  const std::string archive = bytes.substr(kCheckpointHeader);
  if (digest::Sha256Hex(archive) != bytes.substr(8, 64))
    throw InputError(path.string(), "checksum",
                     "the checkpoint does not match its SHA-256 (flipped bytes or a truncated "
                     "write): delete it to train this phase from its start");
  return archive;
}

// The LSTM of the paper or the feed-forward ablation (eigen_net.hpp); only the chosen layers
// are registered, so parameters() and the checkpoint hold exactly that network.
struct NetImpl : torch::nn::Module {
  NetImpl(Architecture a, int f, int h, int w, double dropout)
      : bn(register_module("bn", torch::nn::BatchNorm1d(f))),
        fc(register_module("fc", torch::nn::Linear(h, 1))),
        arch(a),
        features(f),
        hidden(h),
        window(w),
        p(dropout) {
    if (arch == Architecture::kMlp) {
      l1 = register_module("l1", torch::nn::Linear(static_cast<std::int64_t>(w) * f, h));
      l2 = register_module("l2", torch::nn::Linear(h, h));
    } else {
      lstm =
          register_module("lstm", torch::nn::LSTM(torch::nn::LSTMOptions(f, h).batch_first(true)));
    }
  }

  // x: (batch, window, F) -> (batch) in (0, 1). Dropout draws from `gen` (training only).
  torch::Tensor forward(const torch::Tensor& x, at::Generator* gen) {
    const std::int64_t b = x.size(0), w = x.size(1);
    torch::Tensor z = bn->forward(x.reshape({b * w, features})).reshape({b, w, features});
    torch::Tensor last;
    if (arch == Architecture::kMlp) {
      last = torch::relu(l2->forward(torch::relu(l1->forward(z.reshape({b, w * features})))));
    } else {
      last = std::get<0>(lstm->forward(z)).select(1, w - 1);
    }
    if (is_training() && p > 0.0 && gen != nullptr) {
      torch::Tensor mask = torch::empty_like(last).bernoulli_(1.0 - p, *gen).div_(1.0 - p);
      last = last * mask;
    }
    return torch::sigmoid(fc->forward(last)).squeeze(1);
  }

  torch::nn::BatchNorm1d bn;
  torch::nn::LSTM lstm{nullptr};
  torch::nn::Linear l1{nullptr}, l2{nullptr};
  torch::nn::Linear fc;
  Architecture arch;
  std::int64_t features, hidden, window;
  double p;
};
TORCH_MODULE(Net);

torch::ScalarType DtypeOf(Precision p) {
  return p == Precision::kSingle ? torch::kFloat : torch::kDouble;
}

Net MakeNet(Architecture arch,
            int features,
            int hidden,
            int window,
            double dropout,
            Precision precision = Precision::kDouble) {
  Net net(arch, features, hidden, window, dropout);
  net->to(DtypeOf(precision));
  return net;
}

// PyTorch's default initialization (uniform in +-1/sqrt(fan_in) for Linear, +-1/sqrt(h) for the
// LSTM), drawn from our generator instead of the global one.
void InitParameters(Net& net, at::Generator& gen) {
  torch::NoGradGuard no_grad;
  auto linear = [&](torch::nn::Linear& l) {
    const double k = 1.0 / std::sqrt(static_cast<double>(l->options.in_features()));
    l->weight.uniform_(-k, k, gen);
    l->bias.uniform_(-k, k, gen);
  };
  if (net->arch == Architecture::kMlp) {
    linear(net->l1);
    linear(net->l2);
  } else {
    const double k = 1.0 / std::sqrt(static_cast<double>(net->hidden));
    for (torch::Tensor& p : net->lstm->parameters()) p.uniform_(-k, k, gen);
  }
  linear(net->fc);
}

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Eigen::MatrixXd ToEigen(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kDouble).contiguous();
  const std::int64_t rows = c.size(0);
  const std::int64_t cols = c.dim() == 1 ? 1 : c.size(1);
  return Eigen::Map<const RowMajor>(c.data_ptr<double>(), rows, cols);
}

NetWeights ExportWeights(Net& net) {
  NetWeights w;
  w.architecture = net->arch;
  w.features = static_cast<int>(net->features);
  w.hidden = static_cast<int>(net->hidden);
  w.window = net->arch == Architecture::kMlp ? static_cast<int>(net->window) : 0;
  w.bn_eps = net->bn->options.eps();
  w.bn_weight = ToEigen(net->bn->weight);
  w.bn_bias = ToEigen(net->bn->bias);
  w.bn_running_mean = ToEigen(net->bn->running_mean);
  w.bn_running_var = ToEigen(net->bn->running_var);
  if (net->arch == Architecture::kMlp) {
    w.l1_weight = ToEigen(net->l1->weight);
    w.l1_bias = ToEigen(net->l1->bias);
    w.l2_weight = ToEigen(net->l2->weight);
    w.l2_bias = ToEigen(net->l2->bias);
  } else {
    const auto& p = net->lstm->named_parameters();
    w.weight_ih = ToEigen(p["weight_ih_l0"]);
    w.weight_hh = ToEigen(p["weight_hh_l0"]);
    w.bias_ih = ToEigen(p["bias_ih_l0"]);
    w.bias_hh = ToEigen(p["bias_hh_l0"]);
  }
  w.fc_weight = ToEigen(net->fc->weight);
  w.fc_bias = net->fc->bias.item<double>();
  return w;
}

// Copies `src` into `dst` after checking the shape: LibTorch's own loading does not.
void CopyChecked(const torch::Tensor& dst, const Eigen::MatrixXd& src, const char* name) {
  const bool vector = dst.dim() == 1;
  const std::int64_t rows = dst.size(0), cols = vector ? 1 : dst.size(1);
  if (src.rows() != rows || src.cols() != cols)
    throw std::invalid_argument(std::string(name) + ": expected " + std::to_string(rows) + " x " +
                                std::to_string(cols) + ", got " + std::to_string(src.rows()) +
                                " x " + std::to_string(src.cols()));
  const RowMajor rm = src;
  torch::NoGradGuard no_grad;
  dst.copy_(torch::from_blob(const_cast<double*>(rm.data()), dst.sizes(), torch::kDouble));
}

void ImportWeights(Net& net, const NetWeights& w) {
  const std::string e = w.Check();
  if (!e.empty()) throw std::invalid_argument(e);
  CopyChecked(net->bn->weight, w.bn_weight, "bn.weight");
  CopyChecked(net->bn->bias, w.bn_bias, "bn.bias");
  CopyChecked(net->bn->running_mean, w.bn_running_mean, "bn.running_mean");
  CopyChecked(net->bn->running_var, w.bn_running_var, "bn.running_var");
  if (w.architecture != net->arch)
    throw std::invalid_argument(std::string("architecture: expected ") + ToString(net->arch) +
                                ", got " + ToString(w.architecture));
  if (net->arch == Architecture::kMlp) {
    CopyChecked(net->l1->weight, w.l1_weight, "mlp.l1.weight");
    CopyChecked(net->l1->bias, w.l1_bias, "mlp.l1.bias");
    CopyChecked(net->l2->weight, w.l2_weight, "mlp.l2.weight");
    CopyChecked(net->l2->bias, w.l2_bias, "mlp.l2.bias");
  } else {
    auto p = net->lstm->named_parameters();
    CopyChecked(p["weight_ih_l0"], w.weight_ih, "lstm.weight_ih_l0");
    CopyChecked(p["weight_hh_l0"], w.weight_hh, "lstm.weight_hh_l0");
    CopyChecked(p["bias_ih_l0"], w.bias_ih, "lstm.bias_ih_l0");
    CopyChecked(p["bias_hh_l0"], w.bias_hh, "lstm.bias_hh_l0");
  }
  CopyChecked(net->fc->weight, w.fc_weight, "fc.weight");
  torch::NoGradGuard no_grad;
  net->fc->bias.fill_(w.fc_bias);
}

torch::Tensor Loss(const torch::Tensor& y_hat,
                   const torch::Tensor& y,
                   double eta,
                   PenaltySide side) {
  const torch::Tensor d = y_hat - y;
  const torch::Tensor pen = torch::relu(side == PenaltySide::kOver ? d : -d);
  return d.pow(2).mean() + eta * pen.pow(2).mean();
}

// Windows ends[begin, begin + count) as a (count, w, F) tensor.
torch::Tensor Gather(const TrajectoryTable& t,
                     const std::vector<std::int64_t>& ends,
                     const std::int64_t* order,
                     std::size_t count,
                     int w) {
  const std::int64_t f = t.feature_count;
  torch::Tensor x = torch::empty({static_cast<std::int64_t>(count), w, f}, torch::kDouble);
  double* out = x.data_ptr<double>();
  for (std::size_t i = 0; i < count; ++i) {
    const std::int64_t j = ends[static_cast<std::size_t>(order[i])];
    const double* src = t.x.data() + (j - w + 1) * f;
    std::copy(src, src + w * f, out + static_cast<std::int64_t>(i) * w * f);
  }
  return x;
}

torch::Tensor Labels(const TrajectoryTable& t,
                     const std::vector<std::int64_t>& ends,
                     const std::int64_t* order,
                     std::size_t count,
                     const PhaseModel& m) {
  torch::Tensor y = torch::empty({static_cast<std::int64_t>(count)}, torch::kDouble);
  double* out = y.data_ptr<double>();
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t s = static_cast<std::size_t>(ends[static_cast<std::size_t>(order[i])]);
    out[i] = m.Normalize(m.Target(t.t_back_s[s], t.t_back_prev_s[s], t.LabelUnitAt(s)));
  }
  return y;
}

double EvalLoss(Net& net,
                const TrajectoryTable& t,
                const std::vector<std::int64_t>& ends,
                int w,
                const PhaseModel& m,
                PenaltySide side) {
  torch::NoGradGuard no_grad;
  net->eval();
  std::vector<std::int64_t> order(ends.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::int64_t>(i);
  std::vector<torch::Tensor> yh, ys;
  constexpr std::size_t kChunk = 4096;
  const torch::ScalarType dtype = net->fc->weight.scalar_type();  // the network's precision
  for (std::size_t b = 0; b < ends.size(); b += kChunk) {
    const std::size_t n = std::min(kChunk, ends.size() - b);
    yh.push_back(net->forward(Gather(t, ends, order.data() + b, n, w).to(dtype), nullptr));
    ys.push_back(Labels(t, ends, order.data() + b, n, m).to(dtype));
  }
  return Loss(torch::cat(yh), torch::cat(ys), m.hyper.eta, side).item<double>();
}

std::uint64_t EpochSeed(std::uint64_t seed, int epoch) {
  Random r(seed, 0x65706f6368ULL + static_cast<std::uint64_t>(epoch));  // "epoch"
  return r.NextU64();
}

std::vector<torch::Tensor> StateOf(Net& net) {
  std::vector<torch::Tensor> s;
  for (const auto& p : net->named_parameters()) s.push_back(p.value().detach().clone());
  for (const auto& b : net->named_buffers()) s.push_back(b.value().detach().clone());
  return s;
}

void Restore(Net& net, const std::vector<torch::Tensor>& s) {
  torch::NoGradGuard no_grad;
  std::size_t i = 0;
  for (auto& p : net->named_parameters()) p.value().copy_(s.at(i++));
  for (auto& b : net->named_buffers()) b.value().copy_(s.at(i++));
}

std::string Fingerprint(const TrajectoryTable& t,
                        int phase,
                        const HyperParams& h,
                        const std::vector<std::int64_t>& train_ends,
                        const TrainOptions& o) {
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "v1 phase=%d F=%d h=%d p=%.17g b=%d lr=%.17g eta=%.17g n=%zu seed=%llu stride=%d/%d label=%d",
      phase, t.feature_count, h.hidden, h.dropout, h.batch, h.learning_rate, h.eta,
      train_ends.size(), static_cast<unsigned long long>(o.seed), o.train_stride,
      o.validation_stride, static_cast<int>(o.label));
  std::string fp = buf;
  if (o.architecture != Architecture::kLstm) fp += std::string(" arch=") + ToString(o.architecture);
  if (o.precision != Precision::kDouble) fp += std::string(" precision=") + ToString(o.precision);
  if (!o.data_sha256.empty()) fp += " data=" + o.data_sha256;
  return fp;
}

}  // namespace

void TrainOptions::Validate() const {
  auto bad = [](const std::string& f, const std::string& why) {
    throw std::invalid_argument("TrainOptions." + f + ": " + why);
  };
  if (max_epochs < 1) bad("max_epochs", "must be >= 1");
  if (patience < 1) bad("patience", "must be >= 1");
  if (threads < 1) bad("threads", "must be >= 1");
  if (train_stride < 1) bad("train_stride", "must be >= 1");
  if (validation_stride < 1) bad("validation_stride", "must be >= 1");
  if (!(max_epoch_seconds >= 0.0) || !std::isfinite(max_epoch_seconds))
    bad("max_epoch_seconds", "must be finite and >= 0");
}

std::string LibTorchVersion() { return TORCH_VERSION; }

double CustomLoss(const std::vector<double>& y_hat,
                  const std::vector<double>& y,
                  double eta,
                  PenaltySide penalty) {
  if (y_hat.size() != y.size() || y.empty()) throw std::invalid_argument("CustomLoss: sizes");
  double mse = 0.0, pen = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double d = y_hat[i] - y[i];
    const double r = std::max(0.0, penalty == PenaltySide::kOver ? d : -d);
    mse += d * d;
    pen += r * r;
  }
  const double n = static_cast<double>(y.size());
  return mse / n + eta * pen / n;
}

// Where a phase's training stands: restored from a checkpoint or fresh.
struct TrainingState {
  int start_epoch = 1;
  int best_epoch = 0;
  int bad_epochs = 0;
  double best = std::numeric_limits<double>::infinity();
  std::vector<torch::Tensor> best_state;
};

// Restores the network, the optimizer and the state from a checkpoint of this training
// (`fingerprint`); InputError naming the checkpoint when it is of another.
void LoadCheckpoint(const fs::path& ckpt,
                    const std::string& fingerprint,
                    Net& net,
                    torch::optim::Adam& opt,
                    TrainingState* st,
                    TrainResult* result) {
  const std::string archive = ReadCheckpoint(ckpt);
  torch::serialize::InputArchive a;
  a.load_from(archive.data(), archive.size());
  c10::IValue fp;
  a.read("fingerprint", fp);
  if (!fp.isString() || fp.toStringRef() != fingerprint)
    throw InputError(ckpt.string(), "fingerprint",
                     "checkpoint of a different training (" +
                         (fp.isString() ? fp.toStringRef() : std::string("?")) + "), expected " +
                         fingerprint);
  torch::serialize::InputArchive am, ao, ab;
  a.read("model", am);
  net->load(am);
  a.read("optimizer", ao);
  opt.load(ao);
  a.read("best", ab);
  std::size_t i = 0;
  for (torch::Tensor& t : st->best_state) ab.read(std::to_string(i++), t);
  // A fresh tensor per key: reading into a defined tensor keeps its dtype.
  auto get = [&](const char* key) {
    torch::Tensor t;
    a.read(key, t);
    return t;
  };
  st->start_epoch = static_cast<int>(get("epoch").item<std::int64_t>()) + 1;
  st->best_epoch = static_cast<int>(get("best_epoch").item<std::int64_t>());
  st->bad_epochs = static_cast<int>(get("bad_epochs").item<std::int64_t>());
  st->best = get("best_loss").item<double>();
  const torch::Tensor th = get("train_history"), vh = get("validation_history");
  result->train_history.assign(th.data_ptr<double>(), th.data_ptr<double>() + th.numel());
  result->validation_history.assign(vh.data_ptr<double>(), vh.data_ptr<double>() + vh.numel());
  result->resumed = true;
  c10::IValue seconds;  // absent from checkpoints written before it was recorded
  if (a.try_read("epoch_seconds", seconds) && seconds.isDouble())
    result->epoch_seconds = seconds.toDouble();
}

// Writes the checkpoint after `epoch` (atomically, WriteCheckpoint).
void SaveCheckpoint(const fs::path& ckpt,
                    const std::string& fingerprint,
                    Net& net,
                    torch::optim::Adam& opt,
                    const TrainingState& st,
                    int epoch,
                    int bad_epochs_recorded,
                    const TrainResult& result) {
  torch::serialize::OutputArchive a, am, ao, ab;
  net->save(am);
  opt.save(ao);
  for (std::size_t i = 0; i < st.best_state.size(); ++i)
    ab.write(std::to_string(i), st.best_state[i]);
  a.write("fingerprint", c10::IValue(fingerprint));
  a.write("model", am);
  a.write("optimizer", ao);
  a.write("best", ab);
  a.write("epoch", torch::tensor(static_cast<std::int64_t>(epoch)));
  a.write("best_epoch", torch::tensor(static_cast<std::int64_t>(st.best_epoch)));
  a.write("bad_epochs", torch::tensor(static_cast<std::int64_t>(bad_epochs_recorded)));
  a.write("best_loss", torch::tensor(st.best, torch::kDouble));
  a.write("train_history", torch::tensor(result.train_history, torch::kDouble));
  a.write("validation_history", torch::tensor(result.validation_history, torch::kDouble));
  a.write("epoch_seconds", c10::IValue(result.epoch_seconds));
  WriteCheckpoint(a, ckpt);
}

// One epoch over every train_stride-th training window, in an order drawn from (seed, epoch);
// returns the mean training loss.
double TrainEpoch(Net& net,
                  torch::optim::Adam& opt,
                  const TrajectoryTable& table,
                  const std::vector<std::int64_t>& train_ends,
                  int epoch,
                  const HyperParams& hyper,
                  const PhaseModel& m,
                  const TrainOptions& options) {
  const int w = m.spec.window;
  const torch::ScalarType dtype = DtypeOf(options.precision);
  std::vector<std::int64_t> epoch_ends;
  // The epoch's generator is a function of (seed, epoch): a resumed run draws the same.
  at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(EpochSeed(options.seed, epoch));
  const std::size_t s = static_cast<std::size_t>(options.train_stride);
  for (std::size_t i = static_cast<std::size_t>(epoch) % s; i < train_ends.size(); i += s)
    epoch_ends.push_back(train_ends[i]);
  const std::int64_t n = static_cast<std::int64_t>(epoch_ends.size());
  const torch::Tensor perm = torch::randperm(n, gen, torch::TensorOptions().dtype(torch::kLong));
  const std::int64_t* order = perm.data_ptr<std::int64_t>();
  net->train();
  double sum = 0.0;
  std::int64_t counted = 0;
  for (std::int64_t b = 0; b < n; b += hyper.batch) {
    const std::int64_t count = std::min<std::int64_t>(hyper.batch, n - b);
    if (count * w < 2) continue;  // BatchNorm needs two values per feature
    const torch::Tensor x =
        Gather(table, epoch_ends, order + b, static_cast<std::size_t>(count), w).to(dtype);
    const torch::Tensor y =
        Labels(table, epoch_ends, order + b, static_cast<std::size_t>(count), m).to(dtype);
    opt.zero_grad();
    torch::Tensor loss = Loss(net->forward(x, &gen), y, hyper.eta, options.penalty);
    loss.backward();
    opt.step();
    sum += loss.item<double>() * static_cast<double>(count);
    counted += count;
  }
  return counted > 0 ? sum / static_cast<double>(counted) : 0.0;
}

TrainResult TrainPhase(const TrajectoryTable& table,
                       const PhaseLayout& layout,
                       int phase,
                       const HyperParams& hyper,
                       const std::vector<int>& train,
                       const std::vector<int>& validation,
                       const TrainOptions& options,
                       const std::function<void(const EpochReport&)>& progress) {
  hyper.Validate();
  options.Validate();
  if (at::get_num_threads() != options.threads) at::set_num_threads(options.threads);
  const PhaseSpec spec = layout.phases.at(static_cast<std::size_t>(phase));
  const int w = spec.window;
  const std::vector<std::int64_t> train_ends = PhaseWindows(table, layout, phase, train);
  std::vector<std::int64_t> val_ends = PhaseWindows(table, layout, phase, validation);
  if (options.validation_stride > 1) {
    std::vector<std::int64_t> kept;
    for (std::size_t i = 0; i < val_ends.size();
         i += static_cast<std::size_t>(options.validation_stride))
      kept.push_back(val_ends[i]);
    val_ends.swap(kept);
  }
  const std::string phase_name = ToString(spec.kind);
  if (train_ends.size() < 2)
    throw std::invalid_argument("phase " + phase_name + ": fewer than 2 training windows");
  if (val_ends.empty())
    throw std::invalid_argument("phase " + phase_name + ": no validation window");

  TrainResult result;
  PhaseModel& m = result.model;
  m.spec = spec;
  m.hyper = hyper;
  m.label = options.label;
  m.label_min_s = std::numeric_limits<double>::infinity();
  m.label_max_s = -std::numeric_limits<double>::infinity();
  for (std::int64_t j : train_ends) {
    const std::size_t s = static_cast<std::size_t>(j);
    const double target = m.Target(table.t_back_s[s], table.t_back_prev_s[s], table.LabelUnitAt(s));
    m.label_min_s = std::min(m.label_min_s, target);
    m.label_max_s = std::max(m.label_max_s, target);
  }
  if (m.label_max_s - m.label_min_s < 1e-9) m.label_max_s = m.label_min_s + 1.0;  // one label

  Net net = MakeNet(options.architecture, table.feature_count, hyper.hidden, w, hyper.dropout,
                    options.precision);
  at::Generator init_gen = at::make_generator<at::CPUGeneratorImpl>(EpochSeed(options.seed, 0));
  InitParameters(net, init_gen);
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(hyper.learning_rate));

  TrainingState st;
  st.best_state = StateOf(net);
  const std::string fingerprint = Fingerprint(table, phase, hyper, train_ends, options);
  const fs::path ckpt(options.checkpoint_path);
  if (options.resume && !ckpt.empty() && fs::exists(ckpt))
    LoadCheckpoint(ckpt, fingerprint, net, opt, &st, &result);

  bool stopped = st.bad_epochs >= options.patience;
  for (int epoch = st.start_epoch; epoch <= options.max_epochs && !stopped; ++epoch) {
    if (options.cancel != nullptr && options.cancel->load()) {
      result.interrupted = true;
      break;
    }
    // epoch - 1 epochs have run (resumed ones included): stop when one more of their mean
    // length would pass the allowance.
    if (options.max_epoch_seconds > 0.0 && epoch > 1 &&
        result.epoch_seconds * epoch / (epoch - 1) > options.max_epoch_seconds) {
      result.out_of_time = true;
      break;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const double train_loss = TrainEpoch(net, opt, table, train_ends, epoch, hyper, m, options);
    const double val_loss = EvalLoss(net, table, val_ends, w, m, options.penalty);
    const double epoch_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.epoch_seconds += epoch_s;
    result.train_history.push_back(train_loss);
    result.validation_history.push_back(val_loss);
    // A non-finite loss means divergence: stop and keep the best epoch so far.
    const bool improved = std::isfinite(val_loss) && val_loss < st.best;
    if (improved) {
      st.best = val_loss;
      st.best_epoch = epoch;
      st.best_state = StateOf(net);
      st.bad_epochs = 0;
    }
    stopped = !std::isfinite(val_loss) || (!improved && ++st.bad_epochs >= options.patience);
    if (!ckpt.empty())
      SaveCheckpoint(ckpt, fingerprint, net, opt, st, epoch,
                     stopped ? options.patience : st.bad_epochs, result);
    if (progress) {
      EpochReport r;
      r.epoch = epoch;
      r.max_epochs = options.max_epochs;
      r.train_loss = train_loss;
      r.validation_loss = val_loss;
      r.best_validation_loss = st.best;
      r.best_epoch = st.best_epoch;
      r.seconds = epoch_s;
      progress(r);
    }
  }
  Restore(net, st.best_state);
  net->eval();
  m.weights = ExportWeights(net);
  m.metrics.best_epoch = st.best_epoch;
  m.metrics.epochs_run = static_cast<int>(result.validation_history.size());
  m.metrics.train_windows = static_cast<long>(train_ends.size());
  m.metrics.validation_windows = static_cast<long>(val_ends.size());
  m.metrics.validation_loss = st.best;
  std::vector<std::int64_t> train_sample;  // the loss over every stride-th training window
  for (std::size_t i = 0; i < train_ends.size();
       i += static_cast<std::size_t>(options.train_stride))
    train_sample.push_back(train_ends[i]);
  m.metrics.train_loss = EvalLoss(net, table, train_sample, w, m, options.penalty);
  return result;
}

CrossValidationResult CrossValidate(const TrajectoryTable& table,
                                    const PhaseLayout& layout,
                                    int phase,
                                    const HyperParams& hyper,
                                    const std::vector<int>& trajectories,
                                    int folds,
                                    const TrainOptions& options) {
  const std::vector<int> fold = AssignFolds(trajectories, folds, options.seed, table.start);
  CrossValidationResult r;
  for (int f = 0; f < folds; ++f) {
    std::vector<int> tr, va;
    for (std::size_t i = 0; i < trajectories.size(); ++i)
      (fold[i] == f ? va : tr).push_back(trajectories[i]);
    TrainOptions o = options;
    o.seed = options.seed + static_cast<std::uint64_t>(f);
    o.checkpoint_path.clear();
    o.resume = false;
    const TrainResult t = TrainPhase(table, layout, phase, hyper, tr, va, o);
    if (t.interrupted) {
      r.interrupted = true;
      return r;
    }
    r.fold_validation_loss.push_back(t.model.metrics.validation_loss);
    r.fold_best_epoch.push_back(t.model.metrics.best_epoch);
  }
  double s = 0.0;
  for (double v : r.fold_validation_loss) s += v;
  r.mean_validation_loss = s / static_cast<double>(folds);
  return r;
}

struct TorchNet::Impl {
  Net net;
};

TorchNet::TorchNet(const NetWeights& weights)
    : impl_(std::make_unique<Impl>(Impl{MakeNet(weights.architecture,
                                                weights.features,
                                                weights.hidden,
                                                std::max(weights.window, 1),
                                                0.0)})) {
  ImportWeights(impl_->net, weights);
  impl_->net->bn->options.eps(weights.bn_eps);
  impl_->net->eval();
}
TorchNet::~TorchNet() = default;
TorchNet::TorchNet(TorchNet&&) noexcept = default;

double TorchNet::Forward(const double* x, int steps) const {
  torch::NoGradGuard no_grad;
  const std::int64_t f = impl_->net->features;
  const torch::Tensor t =
      torch::from_blob(const_cast<double*>(x), {1, steps, f}, torch::kDouble).clone();
  return impl_->net->forward(t, nullptr).item<double>();
}

}  // namespace ltsg::learn
