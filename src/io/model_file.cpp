// SPDX-License-Identifier: MIT
#include "ltsg/io/model_file.hpp"

#include <fmt/format.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "io/hdf5_internal.hpp"
#include "ltsg/astro/kepler.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/config/family.hpp"
#include "ltsg/digest/sha256.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/results.hpp"

namespace ltsg::io {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

// model.json's hash of itself: the SHA-256 of its JSON with keys sorted, without this key and
// without "name" (the directory's name, which dagger.py --install sets).
constexpr const char* kModelContentKey = "content_sha256";
std::string ModelContentSha256(nlohmann::json j) {
  j.erase(kModelContentKey);
  j.erase("name");
  return digest::Sha256Hex(j.dump());
}
using internal::H5Handle;

[[noreturn]] void Bad(const std::string& file, const std::string& field, const std::string& why) {
  throw InputError(file, field, why, ExitCode::kModel);
}

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void WriteMatrix(hid_t file, const char* name, const Eigen::MatrixXd& m, bool vector) {
  const RowMajor rm = m;
  if (vector) {
    internal::WriteArray(file, name, H5T_NATIVE_DOUBLE, {static_cast<hsize_t>(m.size())},
                         rm.data());
  } else {
    internal::WriteArray(file, name, H5T_NATIVE_DOUBLE,
                         {static_cast<hsize_t>(m.rows()), static_cast<hsize_t>(m.cols())},
                         rm.data());
  }
}

void WriteWeightsUnnamed(const learn::PhaseModel& p, const fs::path& path);

// Errors name the file and its disk.
void WriteWeights(const learn::PhaseModel& p, const fs::path& path) {
  try {
    WriteWeightsUnnamed(p, path);
  } catch (const IoError& e) {
    const std::string what = e.what();
    throw IoError(what.rfind(path.string(), 0) == 0
                      ? what + DiskNote(path.string())
                      : fmt::format("{}: {}{}", path.string(), what, DiskNote(path.string())));
  }
}

void WriteWeightsUnnamed(const learn::PhaseModel& p, const fs::path& path) {
  internal::QuietHdf5();
  H5Handle f{H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
  if (f.id < 0) throw IoError(path.string() + ": cannot create HDF5 file");
  const int version = learn::kModelSchemaVersion;
  internal::WriteAttr(f.id, "schema_version", H5T_NATIVE_INT, &version);
  internal::WriteStringAttr(f.id, "phase", learn::ToString(p.spec.kind));
  const learn::NetWeights& w = p.weights;
  const bool mlp = w.architecture == learn::Architecture::kMlp;
  internal::WriteStringAttr(f.id, "architecture", learn::ToString(w.architecture));
  internal::WriteAttr(f.id, "features", H5T_NATIVE_INT, &w.features);
  internal::WriteAttr(f.id, "hidden", H5T_NATIVE_INT, &w.hidden);
  internal::WriteAttr(f.id, "bn_eps", H5T_NATIVE_DOUBLE, &w.bn_eps);
  WriteMatrix(f.id, "bn.weight", w.bn_weight, true);
  WriteMatrix(f.id, "bn.bias", w.bn_bias, true);
  WriteMatrix(f.id, "bn.running_mean", w.bn_running_mean, true);
  WriteMatrix(f.id, "bn.running_var", w.bn_running_var, true);
  if (mlp) {
    internal::WriteAttr(f.id, "window", H5T_NATIVE_INT, &w.window);
    WriteMatrix(f.id, "mlp.l1.weight", w.l1_weight, false);
    WriteMatrix(f.id, "mlp.l1.bias", w.l1_bias, true);
    WriteMatrix(f.id, "mlp.l2.weight", w.l2_weight, false);
    WriteMatrix(f.id, "mlp.l2.bias", w.l2_bias, true);
  } else {
    WriteMatrix(f.id, "lstm.weight_ih_l0", w.weight_ih, false);
    WriteMatrix(f.id, "lstm.weight_hh_l0", w.weight_hh, false);
    WriteMatrix(f.id, "lstm.bias_ih_l0", w.bias_ih, true);
    WriteMatrix(f.id, "lstm.bias_hh_l0", w.bias_hh, true);
  }
  WriteMatrix(f.id, "fc.weight", w.fc_weight, false);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Constant(1, 1, w.fc_bias);
  WriteMatrix(f.id, "fc.bias", b, true);
  internal::Check(H5Fflush(f.id, H5F_SCOPE_GLOBAL), "flush");
  internal::CloseChecked(f, path.string());
  internal::FsyncChecked(path.string());
}

// `want` holds the architecture, features, hidden size and window model.json declares.
learn::NetWeights ReadWeights(const std::string& path,
                              const learn::NetWeights& want,
                              const std::string& phase) {
  const int features = want.features, hidden = want.hidden;
  internal::QuietHdf5();
  std::error_code ec;
  if (!fs::exists(path, ec)) Bad(path, "", "no such file (listed in model.json)");
  CheckRegularFile(path, ExitCode::kModel);
  if (H5Fis_hdf5(path.c_str()) <= 0) Bad(path, "", "not an HDF5 file (truncated or foreign?)");
  H5Handle f{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (f.id < 0) Bad(path, "", "cannot be opened as HDF5 (truncated or corrupt?)");
  const internal::H5Reader r(path, ExitCode::kModel);
  const int version = r.NumberAttr<int>(f.id, "schema_version", H5T_NATIVE_INT, H5T_INTEGER);
  if (version != learn::kModelSchemaVersion)
    Bad(path, "attribute schema_version",
        fmt::format("{} is not supported (expected {})", version, learn::kModelSchemaVersion));
  // The file says which phase it holds: a far.h5 copied over near.h5 is refused.
  if (!phase.empty() && r.HasAttr(f.id, "phase") && r.StringAttr(f.id, "phase") != phase)
    Bad(path, "attribute phase",
        fmt::format("holds the {} model, model.json lists it as the {} model",
                    r.StringAttr(f.id, "phase"), phase));
  const int fa = r.NumberAttr<int>(f.id, "features", H5T_NATIVE_INT, H5T_INTEGER);
  const int ha = r.NumberAttr<int>(f.id, "hidden", H5T_NATIVE_INT, H5T_INTEGER);
  if (fa != features)
    Bad(path, "attribute features", fmt::format("expected {} (model.json), got {}", features, fa));
  if (ha != hidden)
    Bad(path, "attribute hidden", fmt::format("expected {} (model.json), got {}", hidden, ha));
  // Files written before the attribute existed hold an LSTM.
  const std::string arch =
      r.HasAttr(f.id, "architecture") ? r.StringAttr(f.id, "architecture") : "lstm";
  if (arch != learn::ToString(want.architecture))
    Bad(path, "attribute architecture",
        fmt::format("expected {} (model.json), got {}", learn::ToString(want.architecture), arch));
  const bool mlp = want.architecture == learn::Architecture::kMlp;
  if (mlp) {
    const int wa = r.NumberAttr<int>(f.id, "window", H5T_NATIVE_INT, H5T_INTEGER);
    if (wa != want.window)
      Bad(path, "attribute window",
          fmt::format("expected {} (model.json), got {}", want.window, wa));
  }
  const hsize_t f1 = static_cast<hsize_t>(features), h4 = 4 * static_cast<hsize_t>(hidden),
                h = static_cast<hsize_t>(hidden);
  auto vec = [&](const char* name, hsize_t n) {
    const std::vector<double> v = r.Array<double>(f.id, name, H5T_NATIVE_DOUBLE, H5T_FLOAT, {n});
    return Eigen::VectorXd(
        Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(n)));
  };
  auto mat = [&](const char* name, hsize_t rows, hsize_t cols) {
    const std::vector<double> v =
        r.Array<double>(f.id, name, H5T_NATIVE_DOUBLE, H5T_FLOAT, {rows, cols});
    return Eigen::MatrixXd(Eigen::Map<const RowMajor>(v.data(), static_cast<Eigen::Index>(rows),
                                                      static_cast<Eigen::Index>(cols)));
  };
  learn::NetWeights w;
  w.architecture = want.architecture;
  w.features = features;
  w.hidden = hidden;
  w.window = want.window;
  w.bn_eps = r.NumberAttr<double>(f.id, "bn_eps", H5T_NATIVE_DOUBLE, H5T_FLOAT);
  w.bn_weight = vec("bn.weight", f1);
  w.bn_bias = vec("bn.bias", f1);
  w.bn_running_mean = vec("bn.running_mean", f1);
  w.bn_running_var = vec("bn.running_var", f1);
  if (mlp) {
    w.l1_weight = mat("mlp.l1.weight", h, static_cast<hsize_t>(want.window) * f1);
    w.l1_bias = vec("mlp.l1.bias", h);
    w.l2_weight = mat("mlp.l2.weight", h, h);
    w.l2_bias = vec("mlp.l2.bias", h);
  } else {
    w.weight_ih = mat("lstm.weight_ih_l0", h4, f1);
    w.weight_hh = mat("lstm.weight_hh_l0", h4, h);
    w.bias_ih = vec("lstm.bias_ih_l0", h4);
    w.bias_hh = vec("lstm.bias_hh_l0", h4);
  }
  w.fc_weight = mat("fc.weight", 1, h);
  w.fc_bias = vec("fc.bias", 1)[0];
  const std::string e = w.Check();
  if (!e.empty()) Bad(path, e.substr(0, e.find(':')), e.substr(e.find(':') + 2));
  return w;
}

json MetricsJson(const learn::PhaseMetrics& m) {
  return json{{"best_epoch", m.best_epoch},
              {"epochs_run", m.epochs_run},
              {"train_windows", m.train_windows},
              {"validation_windows", m.validation_windows},
              {"test_windows", m.test_windows},
              {"train_loss", m.train_loss},
              {"validation_loss", m.validation_loss},
              {"test_loss", m.test_loss},
              {"test_mse_s2", m.test_mse_s2},
              {"test_mae_s", m.test_mae_s},
              {"test_unsafe_share", m.test_unsafe_share},
              {"verified_windows", m.verified_windows},
              {"test_verified_share", m.test_verified_share}};
}

// Typed access to model.json fields, each error naming the field.
class Fields {
 public:
  Fields(std::string file, const json& j, std::string prefix)
      : file_(std::move(file)), j_(j), prefix_(std::move(prefix)) {}
  const json& At(const std::string& k) const {
    if (!j_.is_object() || !j_.contains(k)) Bad(file_, prefix_ + k, "missing");
    return j_.at(k);
  }
  std::string Str(const std::string& k) const {
    const json& v = At(k);
    if (!v.is_string()) Bad(file_, prefix_ + k, "expected a string");
    return v.get<std::string>();
  }
  double Num(const std::string& k) const {
    const json& v = At(k);
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      Bad(file_, prefix_ + k, "expected a finite number");
    return v.get<double>();
  }
  // Checked in 64 bits against the destination's range (an int unless said otherwise).
  long Int(const std::string& k, long lo, long hi = std::numeric_limits<int>::max()) const {
    const json& v = At(k);
    if (!v.is_number_integer()) Bad(file_, prefix_ + k, "expected an integer");
    if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
      Bad(file_, prefix_ + k, fmt::format("= {}: must be in [{}, {}]", v.dump(), lo, hi));
    const long x = v.get<long>();
    if (x < lo || x > hi)
      Bad(file_, prefix_ + k, fmt::format("= {}: must be in [{}, {}]", x, lo, hi));
    return x;
  }

 private:
  std::string file_;
  const json& j_;
  std::string prefix_;
};

}  // namespace

void WriteModel(const learn::PredictorModel& m,
                const std::string& dir,
                const std::vector<std::pair<std::string, std::string>>& extra_files) {
  StagingDir staging(dir);  // replaces dir in one step once complete (io/files.hpp)
  const fs::path tmp(staging.path());
  json phases = json::array();
  for (const learn::PhaseModel& p : m.phases) {
    const std::string file =
        p.weights_file.empty() ? std::string(learn::ToString(p.spec.kind)) + ".h5" : p.weights_file;
    WriteWeights(p, tmp / file);
    phases.push_back(json{
        {"phase", learn::ToString(p.spec.kind)},
        {"window", p.spec.window},
        {"weights_file", file},
        {"weights_sha256", digest::Sha256Hex(ReadTextFile((tmp / file).string()))},
        {"architecture",
         {{"type", learn::ToString(p.weights.architecture)},
          {"layers", p.weights.architecture == learn::Architecture::kMlp
                         ? "BatchNorm1d -> flatten window -> Linear -> ReLU -> Linear -> ReLU -> "
                           "Dropout -> Linear -> sigmoid"
                         : "BatchNorm1d -> LSTM(1 layer) -> Dropout -> Linear -> sigmoid"},
          {"features", p.weights.features},
          {"hidden", p.weights.hidden}}},
        {"normalization",
         {{"label", learn::ToString(p.label)}, {"min_s", p.label_min_s}, {"max_s", p.label_max_s}}},
        {"hyperparameters",
         {{"hidden", p.hyper.hidden},
          {"dropout", p.hyper.dropout},
          {"batch", p.hyper.batch},
          {"learning_rate", p.hyper.learning_rate},
          {"eta", p.hyper.eta}}},
        {"metrics", MetricsJson(p.metrics)}});
  }
  json j{{"schema_version", m.schema_version},
         {"name", m.name},
         {"scenario", m.scenario_name},
         {"scenario_hash", m.scenario_hash},
         {"dataset_sha256", m.dataset_sha256},
         {"seed", m.seed},
         {"libtorch_version", m.libtorch_version},
         {"training_setup", m.training_setup},
         {"features", learn::ToString(m.features)},
         {"feature_names", learn::FeatureNames(m.features)},
         {"period_s", m.period_s},
         {"near_distance_km", m.near_distance_km},
         {"phases", phases},
         {"program", json::parse(ProgramIdentityJson())}};
  if (m.family) {
    const learn::OrbitFamily& f = *m.family;
    const auto range = [](const learn::ElementRange& r) { return json::array({r.lo, r.hi}); };
    j["family"] = json{{"name", f.name},
                       {"hash", f.hash},
                       {"loop_hash", f.loop_hash},
                       {"mu_km3_s2", f.mu_km3_s2},
                       {"body_radius_km", f.body_radius_km},
                       {"label_unit", "period"},
                       {"perigee_altitude_km", range(f.perigee_altitude_km)},
                       {"eccentricity", range(f.eccentricity)},
                       {"inclination_rad", range(f.inclination_rad)},
                       {"raan_rad", range(f.raan_rad)},
                       {"argp_rad", range(f.argp_rad)},
                       {"nu0_rad", range(f.nu0_rad)}};
  }
  j[kModelContentKey] = ModelContentSha256(nlohmann::json::parse(j.dump()));
  WriteFileAtomic((tmp / "model.json").string(), j.dump(2) + "\n");
  for (const auto& [name, content] : extra_files) WriteFileAtomic((tmp / name).string(), content);
  staging.Commit();
}

learn::PredictorModel ParseModelManifest(std::string_view text,
                                         const std::string& file,
                                         std::vector<std::string>* weights_sha256) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    Bad(file, "", std::string("not valid JSON (truncated?): ") + e.what());
  }
  const Fields top(file, j, "");
  learn::PredictorModel m;
  m.schema_version = static_cast<int>(top.Int("schema_version", 1));
  if (m.schema_version > learn::kModelSchemaVersion)
    Bad(file, "schema_version",
        fmt::format("{} was written by a newer ltsg; this one reads version {}", m.schema_version,
                    learn::kModelSchemaVersion));
  if (m.schema_version != learn::kModelSchemaVersion)
    Bad(file, "schema_version",
        fmt::format("{} is not supported (expected {})", m.schema_version,
                    learn::kModelSchemaVersion));
  m.name = top.Str("name");
  m.scenario_name = top.Str("scenario");
  m.scenario_hash = top.Str("scenario_hash");
  m.dataset_sha256 = top.Str("dataset_sha256");
  m.seed = static_cast<std::uint64_t>(top.Int("seed", 0, std::numeric_limits<long>::max()));
  m.libtorch_version = top.Str("libtorch_version");
  if (j.contains("training_setup")) m.training_setup = top.Str("training_setup");
  const std::string fs_name = top.Str("features");
  if (!learn::ParseFeatureSet(fs_name, &m.features))
    Bad(file, "features", "\"" + fs_name + "\" is not a feature set (raw_eci, physics, orbit)");
  const json& names = top.At("feature_names");
  std::vector<std::string> name_list;
  if (names.is_array())
    for (const json& n : names) name_list.push_back(n.is_string() ? n.get<std::string>() : "?");
  if (!names.is_array() || name_list != learn::FeatureNames(m.features))
    Bad(file, "feature_names", "do not match the feature set " + fs_name + " (order matters)");
  m.period_s = top.Num("period_s");
  m.near_distance_km = top.Num("near_distance_km");
  if (j.contains("family")) {
    const Fields ff(file, top.At("family"), "family.");
    learn::OrbitFamily f;
    f.name = ff.Str("name");
    f.hash = ff.Str("hash");
    f.loop_hash = ff.Str("loop_hash");
    f.mu_km3_s2 = ff.Num("mu_km3_s2");
    f.body_radius_km = ff.Num("body_radius_km");
    if (ff.Str("label_unit") != "period")
      Bad(file, "family.label_unit", "expected \"period\" (the only unit of family models)");
    if (!(f.mu_km3_s2 > 0.0)) Bad(file, "family.mu_km3_s2", "must be > 0");
    const auto range = [&](const char* key) {
      const json& r = ff.At(key);
      if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number() ||
          !(r[0].get<double>() <= r[1].get<double>()))
        Bad(file, std::string("family.") + key, "expected [lo, hi] with lo <= hi");
      return learn::ElementRange{r[0].get<double>(), r[1].get<double>()};
    };
    f.perigee_altitude_km = range("perigee_altitude_km");
    f.eccentricity = range("eccentricity");
    f.inclination_rad = range("inclination_rad");
    f.raan_rad = range("raan_rad");
    f.argp_rad = range("argp_rad");
    f.nu0_rad = range("nu0_rad");
    if (m.scenario_hash != f.hash)
      Bad(file, "scenario_hash", "a family model's scenario_hash must be its family.hash");
    m.family = f;
  }
  if ((m.features == learn::FeatureSet::kOrbit) != m.family.has_value())
    Bad(file, m.family ? "features" : "family",
        m.family ? "a family model has the orbit features"
                 : "orbit features need a family (the orbits the model flies)");
  const json& phases = top.At("phases");
  if (!phases.is_array() || phases.empty()) Bad(file, "phases", "expected a non-empty array");
  const int features = learn::FeatureCount(m.features);
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const std::string pre = fmt::format("phases[{}].", i);
    const Fields pf(file, phases[i], pre);
    learn::PhaseModel p;
    const std::string kind = pf.Str("phase");
    if (!learn::ParsePhaseKind(kind, &p.spec.kind))
      Bad(file, pre + "phase", "\"" + kind + "\" (expected initial, far, near)");
    for (std::size_t k = 0; k < m.phases.size(); ++k)
      if (m.phases[k].spec.kind == p.spec.kind) Bad(file, pre + "phase", kind + " appears twice");
    p.spec.window = static_cast<int>(pf.Int("window", 1));
    const Fields arch(file, pf.At("architecture"), pre + "architecture.");
    const int feat = static_cast<int>(arch.Int("features", 1));
    if (feat != features)
      Bad(file, pre + "architecture.features",
          fmt::format("expected {} for {}, got {}", features, fs_name, feat));
    const int hidden = static_cast<int>(arch.Int("hidden", 1));
    // Manifests written before the key existed describe an LSTM.
    const std::string type =
        phases[i].at("architecture").contains("type") ? arch.Str("type") : "lstm";
    if (!learn::ParseArchitecture(type, &p.weights.architecture))
      Bad(file, pre + "architecture.type", "\"" + type + "\" (expected lstm or mlp)");
    if (!phases[i].contains("normalization"))
      Bad(file, pre + "normalization", "missing (label min-max statistics)");
    const Fields norm(file, pf.At("normalization"), pre + "normalization.");
    const std::string label = norm.Str("label");
    if (!learn::ParseLabelKind(label, &p.label))
      Bad(file, pre + "normalization.label",
          "\"" + label + "\" (expected t_back_s or increment_s)");
    p.label_min_s = norm.Num("min_s");
    p.label_max_s = norm.Num("max_s");
    if (!(p.label_max_s > p.label_min_s))
      Bad(file, pre + "normalization", "max_s must exceed min_s");
    const Fields hy(file, pf.At("hyperparameters"), pre + "hyperparameters.");
    p.hyper.hidden = static_cast<int>(hy.Int("hidden", 1));
    p.hyper.dropout = hy.Num("dropout");
    p.hyper.batch = static_cast<int>(hy.Int("batch", 1));
    p.hyper.learning_rate = hy.Num("learning_rate");
    p.hyper.eta = hy.Num("eta");
    if (p.hyper.hidden != hidden)
      Bad(file, pre + "hyperparameters.hidden", "differs from architecture.hidden");
    if (phases[i].contains("metrics")) {  // informative: read what is well-typed
      const json& mj = phases[i].at("metrics");
      auto num = [&](const char* k) {
        return mj.is_object() && mj.contains(k) && mj[k].is_number() ? mj[k].get<double>() : 0.0;
      };
      auto count = [&](const char* k) {
        return mj.is_object() && mj.contains(k) && mj[k].is_number_integer() ? mj[k].get<long>()
                                                                             : 0L;
      };
      p.metrics.best_epoch = static_cast<int>(count("best_epoch"));
      p.metrics.epochs_run = static_cast<int>(count("epochs_run"));
      p.metrics.train_windows = count("train_windows");
      p.metrics.validation_windows = count("validation_windows");
      p.metrics.test_windows = count("test_windows");
      p.metrics.train_loss = num("train_loss");
      p.metrics.validation_loss = num("validation_loss");
      p.metrics.test_loss = num("test_loss");
      p.metrics.test_mse_s2 = num("test_mse_s2");
      p.metrics.test_mae_s = num("test_mae_s");
      p.metrics.test_unsafe_share = num("test_unsafe_share");
      p.metrics.verified_windows = count("verified_windows");
      p.metrics.test_verified_share = num("test_verified_share");
    }
    p.weights_file = pf.Str("weights_file");
    if (p.weights_file.find('/') != std::string::npos || p.weights_file.empty() ||
        p.weights_file[0] == '.')
      Bad(file, pre + "weights_file", "must be a plain file name inside the model directory");
    p.weights.features = features;
    p.weights.hidden = hidden;
    p.weights.window = p.weights.architecture == learn::Architecture::kMlp ? p.spec.window : 0;
    const std::string sha = pf.Str("weights_sha256");
    if (weights_sha256 != nullptr) weights_sha256->push_back(sha);
    m.phases.push_back(std::move(p));
  }
  return m;
}

learn::PredictorModel ReadModel(const std::string& dir, const config::Scenario* scenario) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) Bad(dir, "", "no such model directory");
  if (!fs::is_directory(dir, ec)) Bad(dir, "", "expected a model directory holding model.json");
  const std::string file = (fs::path(dir) / "model.json").string();
  if (!fs::exists(file, ec)) Bad(file, "", "no such file: not a model directory");
  std::vector<std::string> shas;
  const std::string text = ReadTextFile(file, ExitCode::kModel);
  learn::PredictorModel m = ParseModelManifest(text, file, &shas);
  for (std::size_t i = 0; i < m.phases.size(); ++i) {
    learn::PhaseModel& p = m.phases[i];
    const std::string pre = fmt::format("phases[{}].", i);
    const std::string wpath = (fs::path(dir) / p.weights_file).string();
    if (!fs::exists(wpath, ec))
      Bad(wpath, "", "no such file (listed in model.json " + pre + "weights_file)");
    if (digest::Sha256Hex(ReadTextFile(wpath, ExitCode::kModel)) != shas[i])
      Bad(wpath, "",
          "SHA-256 differs from model.json " + pre +
              "weights_sha256: the file was modified, truncated or replaced");
    p.weights = ReadWeights(wpath, p.weights, learn::ToString(p.spec.kind));
  }
  if (scenario != nullptr && m.family) {
    const std::string why = config::WhyOutside(*m.family, *scenario);
    const auto refuse = [&](const char* hint) {
      Bad(file, "family",
          fmt::format("model of the orbit family \"{}\", and {} (\"{}\"): {}{}", m.family->name,
                      scenario->source, scenario->name, why, hint));
    };
    // Another loop is another model, whatever the user asks; an orbit outside, their choice.
    if (scenario->loop_hash != m.family->loop_hash) refuse(": retrain, or pass --models");
    if (!why.empty() && scenario->outside_family != "warn")
      refuse(
          "; --set learning.outside_family=warn flies it anyway (every proposal is still "
          "verified)");
    if (!why.empty())
      fmt::print(stderr,
                 "ltsg: warning: {}: family: {} is outside the orbit family \"{}\" ({}); flown "
                 "anyway (learning.outside_family = \"warn\"), every proposal verified\n",
                 file, scenario->source, m.family->name, why);
  }
  if (scenario != nullptr) {
    if (!m.family && m.scenario_hash != scenario->hash)
      Bad(file, "scenario_hash",
          fmt::format("model trained for scenario \"{}\" ({}), not for {} \"{}\" ({}): retrain or "
                      "pass --models",
                      m.scenario_name, m.scenario_hash.substr(0, 12), scenario->source,
                      scenario->name, scenario->hash.substr(0, 12)));
    // The period sets the phase features: outside the hashes, so checked against the orbit.
    const double period =
        astro::KeplerOrbit(scenario->chief, scenario->closed_loop.mu_km3_s2).period_s();
    if (!m.family && !(std::abs(m.period_s - period) <= 1e-9 * period))
      Bad(file, "period_s",
          fmt::format("= {} s, but the scenario's Chief period is {} s: the file was edited, or "
                      "trained for another orbit",
                      m.period_s, period));
    // Raw ECI features are ~7000 km where the relative state near docking is metres: after
    // normalization that difference is below float32's resolution (docs/learning.md).
    if (m.features == learn::FeatureSet::kRawEci &&
        scenario->inference.precision == learn::Precision::kSingle)
      Bad(file, "features",
          fmt::format("raw_eci cannot run with learning.inference_precision = \"single\" in {} "
                      "(the relative state near docking is below float32's resolution): use "
                      "\"double\"",
                      scenario->source));
    if (std::abs(m.near_distance_km - scenario->phases.near_distance_km) > 1e-12)
      Bad(file, "near_distance_km",
          fmt::format("{} differs from the scenario's learning.near_distance_km = {}",
                      m.near_distance_km, scenario->phases.near_distance_km));
    for (const learn::PhaseSpec& want : scenario->phases.phases) {
      const learn::PhaseModel* got = nullptr;
      for (const auto& p : m.phases)
        if (p.spec.kind == want.kind) got = &p;
      const std::string name = learn::ToString(want.kind);
      if (got == nullptr) Bad(file, "phases", "no " + name + " model, which the scenario uses");
      if (got->spec.window != want.window)
        Bad(file, "phases." + name + ".window",
            fmt::format("= {}, the scenario's learning.window_{} = {}", got->spec.window, name,
                        want.window));
    }
    if (m.phases.size() != scenario->phases.phases.size())
      Bad(file, "phases",
          fmt::format("{} phase models, the scenario uses {}", m.phases.size(),
                      scenario->phases.phases.size()));
  }
  // model.json as a whole is bound (its normalization, windows, periods change a flight): only
  // the name, which is the directory's, may be edited. Checked last, so that a named field
  // that is wrong is reported as such first.
  const nlohmann::json j = nlohmann::json::parse(text);
  const std::string content = ModelContentSha256(j);
  if (!j.contains(kModelContentKey))
    Bad(file, kModelContentKey,
        fmt::format("missing: written by an ltsg before model.json carried its content hash, or "
                    "edited; retrain it (its content hashes to {})",
                    content));
  if (!j[kModelContentKey].is_string() || j[kModelContentKey].get<std::string>() != content)
    Bad(file, kModelContentKey,
        fmt::format("{} does not match the content ({}): model.json was edited or damaged (only "
                    "\"name\" may be changed); retrain, or restore the file",
                    j[kModelContentKey].dump(), content));
  return m;
}

}  // namespace ltsg::io
