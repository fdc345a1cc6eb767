// SPDX-License-Identifier: MIT
// Layout of the governor file: docs/flight.md, "The governor file". Everything little-endian.
#include "ltsg/flight/governor_file.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <stdexcept>
#include <utility>

#include "ltsg/common/check.hpp"

namespace ltsg::flight {
namespace {

constexpr std::array<char, 8> kMagic = {'L', 'T', 'S', 'G', 'G', 'O', 'V', '\0'};
constexpr std::uint32_t kEndianMarker = 0x01020304u;
constexpr std::size_t kHeaderBytes = 32;

constexpr std::uint32_t Tag(const char (&t)[5]) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(t[0])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(t[1])) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(t[2])) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(t[3])) << 24;
}
constexpr std::uint32_t kMeta = Tag("META"), kLoop = Tag("LOOP"), kOrbit = Tag("ORBT"),
                        kEphemeris = Tag("EPHM"), kGains = Tag("GAIN"), kCert = Tag("CERT"),
                        kGovernor = Tag("GOVR"), kMission = Tag("MISN"), kPredictor = Tag("PRED");

std::string TagName(std::uint32_t t) {
  std::string s(4, ' ');
  for (int i = 0; i < 4; ++i)
    s[static_cast<std::size_t>(i)] = static_cast<char>((t >> (8 * i)) & 0xff);
  return s;
}

// --- writing --------------------------------------------------------------------------------

class Writer {
 public:
  void U8(std::uint8_t v) { bytes_.push_back(v); }
  void U32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void U64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void I32(int v) { U32(static_cast<std::uint32_t>(v)); }
  void I64(long v) { U64(static_cast<std::uint64_t>(static_cast<std::int64_t>(v))); }
  void F64(double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    U64(u);
  }
  void F32(float v) {
    std::uint32_t u;
    std::memcpy(&u, &v, sizeof u);
    U32(u);
  }
  void Str(const std::string& s) {
    U32(static_cast<std::uint32_t>(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  // A matrix as rows, cols, then its values row-major.
  template <typename M>
  void Mat(const M& m) {
    U32(static_cast<std::uint32_t>(m.rows()));
    U32(static_cast<std::uint32_t>(m.cols()));
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      for (Eigen::Index c = 0; c < m.cols(); ++c) F64(m(r, c));
  }
  void Values(const std::vector<double>& v, astro::TablePrecision p) {
    for (const double x : v) {
      if (p == astro::TablePrecision::kSingle)
        F32(static_cast<float>(x));
      else
        F64(x);
    }
  }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

void WriteLoop(Writer& w, const governor::ClosedLoopOptions& o) {
  w.F64(o.mu_km3_s2);
  w.F64(o.dt_s);
  w.F64(o.table_step_s);
  w.I32(o.substeps);
  for (int i = 0; i < 6; ++i) w.F64(o.gains.q_diag[i]);
  for (int i = 0; i < 3; ++i) w.F64(o.gains.r_diag[i]);
  w.F64(o.gains.dare.tolerance);
  w.I32(o.gains.dare.max_iterations);
  w.F64(o.gains.dare.max_relative_residual);
  const constraints::ConstraintOptions& c = o.constraints;
  w.U32(c.approach == constraints::ApproachSide::kPlusVbar ? 1u : 0u);
  for (const double v :
       {c.cone_half_angle_rad, c.u_max_km_s2, c.g1_km, c.g2_1_s, c.g3_km_s, c.r_contact_km,
        c.contact_speed_km_s, c.cone_margin_km, c.violation_tol, c.thrust_rel_tol})
    w.F64(v);
}

void WriteCertificate(Writer& w, const governor::TerminalCertificate::Tables& t) {
  const governor::CertificateOptions& o = t.options;
  for (const double v :
       {o.max_shift_s, o.min_shift_s, o.shift_ratio, o.phase_step_s, o.floor_safety, o.rho_margin})
    w.F64(v);
  w.I32(o.check_every_steps);
  const governor::CertificateSummary& s = t.summary;
  w.U8(s.available ? 1 : 0);
  for (const double v : {s.rho, s.kappa_r, s.kappa_v, s.kappa_u, s.sigma, s.floor_km,
                         s.r_saturation, s.r_invariant_lo, s.r_invariant_hi})
    w.F64(v);
  w.Mat(t.S);
  for (const double v : {t.shift_sign, t.r_cap, t.radius_at_zero, t.log_ratio}) w.F64(v);
  w.U32(static_cast<std::uint32_t>(t.radius.size()));
  for (const double r : t.radius) w.F64(r);
}

void WriteGovernor(Writer& w, GovernorKind kind, const governor::HybridOptions& o) {
  w.U32(static_cast<std::uint32_t>(kind));
  w.U32(o.tsg.verification == governor::Verification::kCertified ? 1u : 0u);
  w.F64(o.tsg.tolerance_s);
  w.I32(o.tsg.max_iterations);
  w.U8(o.tsg.test_zero_first ? 1 : 0);
  w.F64(o.tsg.initial_search_step_s);
  w.I64(o.tsg.max_prediction_steps);
  w.I32(o.n1);
  w.I32(o.n2);
  w.F64(o.eps_s);
  w.U8(o.extrapolate ? 1 : 0);
  w.I32(o.lanes);  // absent from files written before lanes: 1
}

void WriteWeights(Writer& w, const learn::NetWeights& n) {
  w.U32(n.architecture == learn::Architecture::kMlp ? 1u : 0u);
  w.I32(n.features);
  w.I32(n.hidden);
  w.I32(n.window);
  w.F64(n.bn_eps);
  for (const Eigen::VectorXd* v : {&n.bn_weight, &n.bn_bias, &n.bn_running_mean, &n.bn_running_var})
    w.Mat(*v);
  w.Mat(n.weight_ih);
  w.Mat(n.weight_hh);
  w.Mat(n.bias_ih);
  w.Mat(n.bias_hh);
  w.Mat(n.l1_weight);
  w.Mat(n.l1_bias);
  w.Mat(n.l2_weight);
  w.Mat(n.l2_bias);
  w.Mat(n.fc_weight);
  w.F64(n.fc_bias);
}

void WritePredictor(Writer& w,
                    const learn::PredictorModel& m,
                    learn::Precision precision,
                    bool portable) {
  w.U32(m.features == learn::FeatureSet::kRawEci ? 0u : 1u);
  w.F64(m.period_s);
  w.F64(m.near_distance_km);
  w.U32(precision == learn::Precision::kSingle ? 1u : 0u);
  w.U32(portable ? 1u : 0u);
  w.U32(static_cast<std::uint32_t>(m.phases.size()));
  for (const learn::PhaseModel& p : m.phases) {
    w.U32(static_cast<std::uint32_t>(p.spec.kind));
    w.I32(p.spec.window);
    w.U32(p.label == learn::LabelKind::kIncrement ? 1u : 0u);
    w.F64(p.label_min_s);
    w.F64(p.label_max_s);
    WriteWeights(w, p.weights);
  }
}

// --- reading --------------------------------------------------------------------------------

// Bounds-checked reads of one section; after the first fault every read returns 0 and ok() is
// false, so a decoder checks once at its end.
class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  bool ok() const { return ok_; }
  bool done() const { return p_ == end_; }
  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }
  std::uint8_t U8() {
    if (!Need(1)) return 0;
    return *p_++;
  }
  std::uint32_t U32() {
    if (!Need(4)) return 0;
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p_[i]) << (8 * i);
    p_ += 4;
    return v;
  }
  std::uint64_t U64() {
    if (!Need(8)) return 0;
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p_[i]) << (8 * i);
    p_ += 8;
    return v;
  }
  void Skip(std::size_t n) {
    if (Need(n)) p_ += n;
  }
  int I32() { return static_cast<int>(static_cast<std::int32_t>(U32())); }
  long I64() { return static_cast<long>(static_cast<std::int64_t>(U64())); }
  double F64() {
    const std::uint64_t u = U64();
    double v;
    std::memcpy(&v, &u, sizeof v);
    return v;
  }
  float F32() {
    const std::uint32_t u = U32();
    float v;
    std::memcpy(&v, &u, sizeof v);
    return v;
  }
  std::string Str() {
    const std::uint32_t n = U32();
    if (!Need(n)) return {};
    std::string s(reinterpret_cast<const char*>(p_), n);
    p_ += n;
    return s;
  }
  template <typename M>
  bool Mat(M* m, Eigen::Index rows, Eigen::Index cols) {
    const std::uint32_t r = U32(), c = U32();
    if (!ok_ || static_cast<Eigen::Index>(r) != rows || static_cast<Eigen::Index>(c) != cols)
      return ok_ = false;
    if (!Need(static_cast<std::size_t>(r) * c * 8)) return false;
    m->resize(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j) (*m)(i, j) = F64();
    return ok_;
  }
  // A matrix of any shape up to `max_values` values (the network's, checked by NetWeights).
  template <typename M>
  bool AnyMat(M* m, std::size_t max_values) {
    const std::uint32_t r = U32(), c = U32();
    const std::size_t n = static_cast<std::size_t>(r) * c;
    if (!ok_ || n > max_values || !Need(n * 8)) return ok_ = false;
    if constexpr (M::ColsAtCompileTime == 1) {
      if (c != 1) return ok_ = false;
      m->resize(r);
    } else {
      m->resize(r, c);
    }
    for (std::uint32_t i = 0; i < r; ++i)
      for (std::uint32_t j = 0; j < c; ++j) (*m)(i, j) = F64();
    return ok_;
  }
  bool Values(std::size_t count, astro::TablePrecision p, std::vector<double>* out) {
    const std::size_t width = p == astro::TablePrecision::kSingle ? 4 : 8;
    if (count > left() / width) return ok_ = false;
    out->resize(count);
    for (double& v : *out) v = p == astro::TablePrecision::kSingle ? F32() : F64();
    return ok_;
  }

 private:
  bool Need(std::size_t n) {
    if (!ok_ || left() < n) {
      ok_ = false;
      return false;
    }
    return true;
  }
  const std::uint8_t* p_;
  const std::uint8_t* end_;
  bool ok_ = true;
};

bool AllFinite(std::initializer_list<double> v) {
  for (const double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

bool ReadLoop(Reader& r, governor::ClosedLoopOptions* o) {
  o->mu_km3_s2 = r.F64();
  o->dt_s = r.F64();
  o->table_step_s = r.F64();
  o->substeps = r.I32();
  for (int i = 0; i < 6; ++i) o->gains.q_diag[i] = r.F64();
  for (int i = 0; i < 3; ++i) o->gains.r_diag[i] = r.F64();
  o->gains.dare.tolerance = r.F64();
  o->gains.dare.max_iterations = r.I32();
  o->gains.dare.max_relative_residual = r.F64();
  constraints::ConstraintOptions& c = o->constraints;
  const std::uint32_t side = r.U32();
  c.approach =
      side == 1 ? constraints::ApproachSide::kPlusVbar : constraints::ApproachSide::kMinusVbar;
  for (double* v :
       {&c.cone_half_angle_rad, &c.u_max_km_s2, &c.g1_km, &c.g2_1_s, &c.g3_km_s, &c.r_contact_km,
        &c.contact_speed_km_s, &c.cone_margin_km, &c.violation_tol, &c.thrust_rel_tol})
    *v = r.F64();
  return r.ok() && side <= 1 && o->mu_km3_s2 > 0.0 && o->dt_s > 0.0 && o->table_step_s > 0.0 &&
         o->substeps >= 1 && AllFinite({o->mu_km3_s2, o->dt_s, o->table_step_s}) &&
         o->gains.r_diag.minCoeff() > 0.0 && c.u_max_km_s2 > 0.0 && c.r_contact_km > 0.0 &&
         AllFinite({c.cone_half_angle_rad, c.u_max_km_s2, c.g1_km, c.g2_1_s, c.g3_km_s,
                    c.r_contact_km, c.contact_speed_km_s, c.cone_margin_km});
}

bool ReadCertificate(Reader& r, governor::TerminalCertificate::Tables* t) {
  governor::CertificateOptions& o = t->options;
  for (double* v : {&o.max_shift_s, &o.min_shift_s, &o.shift_ratio, &o.phase_step_s,
                    &o.floor_safety, &o.rho_margin})
    *v = r.F64();
  o.check_every_steps = r.I32();
  governor::CertificateSummary& s = t->summary;
  s.available = r.U8() == 1;
  for (double* v : {&s.rho, &s.kappa_r, &s.kappa_v, &s.kappa_u, &s.sigma, &s.floor_km,
                    &s.r_saturation, &s.r_invariant_lo, &s.r_invariant_hi})
    *v = r.F64();
  s.message = s.available ? "available (from the governor file)" : "not available";
  r.Mat(&t->S, 6, 6);
  for (double* v : {&t->shift_sign, &t->r_cap, &t->radius_at_zero, &t->log_ratio}) *v = r.F64();
  const std::uint32_t n = r.U32();
  if (!r.Values(n, astro::TablePrecision::kDouble, &t->radius)) return false;
  bool ok = r.ok() && o.min_shift_s > 0.0 && o.max_shift_s > o.min_shift_s && o.shift_ratio > 1.0 &&
            o.phase_step_s > 0.0 && o.floor_safety >= 1.0 && o.rho_margin >= 0.0 &&
            o.check_every_steps >= 1 && (t->shift_sign == 1.0 || t->shift_sign == -1.0) &&
            t->S.allFinite() && AllFinite({t->r_cap, t->radius_at_zero, t->log_ratio}) &&
            t->r_cap >= 0.0 && t->radius_at_zero >= 0.0 && (!s.available || t->log_ratio > 0.0);
  for (const double x : t->radius) ok = ok && std::isfinite(x) && x >= 0.0;
  return ok;
}

bool ReadGovernor(Reader& r, GovernorKind* kind, governor::HybridOptions* o) {
  const std::uint32_t k = r.U32();
  *kind = k == 1 ? GovernorKind::kLtsg : GovernorKind::kTsg;
  const std::uint32_t v = r.U32();
  o->tsg.verification = v == 1 ? governor::Verification::kCertified : governor::Verification::kFull;
  o->tsg.tolerance_s = r.F64();
  o->tsg.max_iterations = r.I32();
  o->tsg.test_zero_first = r.U8() == 1;
  o->tsg.initial_search_step_s = r.F64();
  o->tsg.max_prediction_steps = r.I64();
  o->n1 = r.I32();
  o->n2 = r.I32();
  o->eps_s = r.F64();
  o->extrapolate = r.U8() == 1;
  o->lanes = r.left() >= 4 ? r.I32() : 1;
  return r.ok() && o->lanes >= 1 && o->lanes <= governor::kMaxLanes && k <= 1 && v <= 1 &&
         o->tsg.tolerance_s > 0.0 && o->tsg.max_iterations >= 1 &&
         o->tsg.initial_search_step_s > 0.0 && o->tsg.max_prediction_steps >= 0 && o->n1 >= 1 &&
         o->n2 >= 1 && o->eps_s >= 0.0 &&
         AllFinite({o->tsg.tolerance_s, o->tsg.initial_search_step_s, o->eps_s});
}

bool ReadWeights(Reader& r, learn::NetWeights* n) {
  constexpr std::size_t kMaxValues = std::size_t{1} << 24;  // 16 M parameters per matrix
  n->architecture = r.U32() == 1 ? learn::Architecture::kMlp : learn::Architecture::kLstm;
  n->features = r.I32();
  n->hidden = r.I32();
  n->window = r.I32();
  n->bn_eps = r.F64();
  for (Eigen::VectorXd* v : {&n->bn_weight, &n->bn_bias, &n->bn_running_mean, &n->bn_running_var})
    r.AnyMat(v, kMaxValues);
  r.AnyMat(&n->weight_ih, kMaxValues);
  r.AnyMat(&n->weight_hh, kMaxValues);
  r.AnyMat(&n->bias_ih, kMaxValues);
  r.AnyMat(&n->bias_hh, kMaxValues);
  r.AnyMat(&n->l1_weight, kMaxValues);
  r.AnyMat(&n->l1_bias, kMaxValues);
  r.AnyMat(&n->l2_weight, kMaxValues);
  r.AnyMat(&n->l2_bias, kMaxValues);
  r.AnyMat(&n->fc_weight, kMaxValues);
  n->fc_bias = r.F64();
  return r.ok();
}

bool ReadPredictor(Reader& r,
                   learn::PredictorModel* m,
                   learn::InferenceOptions* inference,
                   std::string* why) {
  m->features = r.U32() == 0 ? learn::FeatureSet::kRawEci : learn::FeatureSet::kPhysics;
  m->period_s = r.F64();
  m->near_distance_km = r.F64();
  inference->precision = r.U32() == 1 ? learn::Precision::kSingle : learn::Precision::kDouble;
  inference->isa = r.U32() == 1 ? learn::InstructionSet::kPortable : learn::BestInstructionSet();
  const std::uint32_t phases = r.U32();
  if (!r.ok() || phases < 1 || phases > 3) return false;
  m->phases.resize(phases);
  for (learn::PhaseModel& p : m->phases) {
    const std::uint32_t kind = r.U32();
    p.spec.kind = static_cast<learn::PhaseKind>(kind <= 2 ? kind : 0);
    p.spec.window = r.I32();
    p.label = r.U32() == 1 ? learn::LabelKind::kIncrement : learn::LabelKind::kTBack;
    p.label_min_s = r.F64();
    p.label_max_s = r.F64();
    if (!ReadWeights(r, &p.weights) || kind > 2 || p.spec.window < 1 ||
        !AllFinite({p.label_min_s, p.label_max_s}))
      return false;
    const std::string e = p.weights.Check();
    if (!e.empty()) {
      *why = "network of phase " + std::string(learn::ToString(p.spec.kind)) + ": " + e;
      return false;
    }
    if (p.weights.features != learn::FeatureCount(m->features)) {
      *why = "network input features do not match the feature set";
      return false;
    }
  }
  return r.ok() && m->period_s > 0.0 && m->near_distance_km > 0.0 &&
         AllFinite({m->period_s, m->near_distance_km});
}

std::string Detail(long count, const char* unit, astro::TablePrecision p) {
  return std::to_string(count) + " " + unit + ", " + astro::ToString(p);
}

std::size_t WeightBytes(const learn::NetWeights& n) {
  const auto b = [](const auto& m) { return static_cast<std::size_t>(m.size()) * sizeof(double); };
  return b(n.bn_weight) + b(n.bn_bias) + b(n.bn_running_mean) + b(n.bn_running_var) +
         b(n.weight_ih) + b(n.weight_hh) + b(n.bias_ih) + b(n.bias_hh) + b(n.l1_weight) +
         b(n.l1_bias) + b(n.l2_weight) + b(n.l2_bias) + b(n.fc_weight) + sizeof(double);
}

}  // namespace

const char* ToString(GovernorKind k) { return k == GovernorKind::kLtsg ? "ltsg" : "tsg"; }

std::uint32_t Crc32(const std::uint8_t* data, std::size_t size) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::vector<std::uint8_t> EncodeGovernorFile(const governor::ClosedLoopModel& model,
                                             const governor::TerminalCertificate* certificate,
                                             const GovernorFileSettings& s) {
  LTSG_CHECK_ARG(s.kind != GovernorKind::kLtsg || s.predictor != nullptr,
                 "an L-TSG governor file needs its predictor model");
  LTSG_CHECK_ARG(s.predictor == nullptr || s.predictor->features != learn::FeatureSet::kOrbit,
                 "a family model (orbit features) is not in governor files v1");
  LTSG_CHECK_ARG(
      s.options.tsg.verification != governor::Verification::kCertified || certificate != nullptr,
      "certified verification needs the certificate");
  s.options.Validate();
  std::vector<std::pair<std::uint32_t, std::vector<std::uint8_t>>> sections;
  auto section = [&](std::uint32_t tag, auto&& fill) {
    Writer w;
    fill(w);
    sections.emplace_back(tag, std::move(w.bytes()));
  };
  section(kMeta, [&](Writer& w) {
    w.Str(s.scenario_name);
    w.Str(s.scenario_hash);
    w.Str(s.model_name);
  });
  section(kLoop, [&](Writer& w) { WriteLoop(w, model.options()); });
  section(kOrbit, [&](Writer& w) {
    const astro::OrbitalElements& e = model.ephemeris().orbit().elements();
    for (const double v : {e.a_km, e.e, e.i_rad, e.raan_rad, e.argp_rad, e.nu_rad}) w.F64(v);
  });
  section(kEphemeris, [&](Writer& w) {
    const astro::ChiefEphemeris& eph = model.ephemeris();
    w.I32(eph.size());
    w.U32(static_cast<std::uint32_t>(eph.precision()));
    w.Values(eph.NodeValues(), eph.precision());
  });
  section(kGains, [&](Writer& w) {
    const control::GainSchedule& g = model.gains();
    w.I32(g.size());
    w.F64(g.node_step_s());
    w.U32(static_cast<std::uint32_t>(g.precision()));
    w.Values(g.NodeValues(), g.precision());
  });
  if (certificate != nullptr)
    section(kCert, [&](Writer& w) { WriteCertificate(w, certificate->tables()); });
  section(kGovernor, [&](Writer& w) { WriteGovernor(w, s.kind, s.options); });
  section(kMission, [&](Writer& w) {
    for (int i = 0; i < 6; ++i) w.F64(s.mission.deputy0[i]);
    w.I64(s.mission.update_every_steps);
    w.I64(s.mission.total_steps);
  });
  if (s.kind == GovernorKind::kLtsg)
    section(kPredictor, [&](Writer& w) {
      WritePredictor(w, *s.predictor, s.inference_precision, s.portable_inference);
    });

  Writer body;
  for (auto& [tag, bytes] : sections) {
    body.U32(tag);
    body.U32(0);
    body.U64(bytes.size());
    body.bytes().insert(body.bytes().end(), bytes.begin(), bytes.end());
  }
  Writer out;
  for (const char c : kMagic) out.U8(static_cast<std::uint8_t>(c));
  out.U32(kGovernorFileVersion);
  out.U32(kEndianMarker);
  out.U64(kHeaderBytes + body.bytes().size());
  out.U32(Crc32(body.bytes().data(), body.bytes().size()));
  out.U32(static_cast<std::uint32_t>(sections.size()));
  out.bytes().insert(out.bytes().end(), body.bytes().begin(), body.bytes().end());
  return std::move(out.bytes());
}

FlightGovernor::~FlightGovernor() = default;

std::unique_ptr<FlightGovernor> FlightGovernor::Load(const std::uint8_t* data,
                                                     std::size_t size,
                                                     std::string* error) {
  auto fail = [&](const std::string& why) -> std::unique_ptr<FlightGovernor> {
    *error = why;
    return nullptr;
  };
  if (data == nullptr || size < kHeaderBytes)
    return fail("header: " + std::to_string(size) + " bytes, a governor file has at least 32");
  if (std::memcmp(data, kMagic.data(), kMagic.size()) != 0)
    return fail("header: not a governor file (magic is not \"LTSGGOV\")");
  Reader h(data + 8, kHeaderBytes - 8);
  const std::uint32_t version = h.U32(), endian = h.U32();
  const std::uint64_t total = h.U64();
  const std::uint32_t crc = h.U32(), count = h.U32();
  if (endian != kEndianMarker) return fail("header: byte order marker is not little-endian");
  if (version != kGovernorFileVersion)
    return fail("header: format version " + std::to_string(version) + ", this ltsg reads " +
                std::to_string(kGovernorFileVersion) +
                (version > kGovernorFileVersion ? " (written by a newer ltsg)" : ""));
  if (total != size)
    return fail("header: declares " + std::to_string(total) + " bytes, the file has " +
                std::to_string(size) + " (truncated or padded)");
  const std::uint32_t actual = Crc32(data + kHeaderBytes, size - kHeaderBytes);
  if (actual != crc) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "checksum: CRC-32 0x%08x, the header says 0x%08x", actual, crc);
    return fail(buf);
  }

  std::unique_ptr<FlightGovernor> g(new FlightGovernor());
  g->crc32_ = crc;
  governor::ClosedLoopOptions loop;
  astro::OrbitalElements chief;
  int eph_n = 0, gain_n = 0;
  double gain_step = 0.0;
  astro::TablePrecision eph_p = astro::TablePrecision::kDouble, gain_p = eph_p;
  std::vector<double> eph_values, gain_values;
  std::optional<governor::TerminalCertificate::Tables> cert;
  governor::HybridOptions options;
  std::optional<learn::PredictorModel> predictor;
  learn::InferenceOptions inference;
  std::uint32_t seen = 0;                    // bit per required section
  std::size_t file_bytes[4] = {0, 0, 0, 0};  // ephemeris, gains, certificate, network

  Reader body(data + kHeaderBytes, size - kHeaderBytes);
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::uint32_t tag = body.U32();
    body.U32();
    const std::uint64_t bytes = body.U64();
    if (!body.ok() || bytes > body.left())
      return fail("section " + std::to_string(i) + ": length runs past the end of the file");
    const std::uint8_t* payload = data + (size - body.left());
    body.Skip(static_cast<std::size_t>(bytes));
    Reader r(payload, static_cast<std::size_t>(bytes));
    const std::string name = "section " + TagName(tag);
    std::string why;
    bool ok = true;
    if (tag == kMeta) {
      g->scenario_name_ = r.Str();
      g->scenario_hash_ = r.Str();
      g->model_name_ = r.Str();
      ok = r.ok();
      seen |= 1u;
    } else if (tag == kLoop) {
      ok = ReadLoop(r, &loop);
      seen |= 2u;
    } else if (tag == kOrbit) {
      for (double* v :
           {&chief.a_km, &chief.e, &chief.i_rad, &chief.raan_rad, &chief.argp_rad, &chief.nu_rad})
        *v = r.F64();
      ok = r.ok() && chief.a_km > 0.0 && chief.e >= 0.0 && chief.e < 1.0 &&
           AllFinite({chief.i_rad, chief.raan_rad, chief.argp_rad, chief.nu_rad});
      seen |= 4u;
    } else if (tag == kEphemeris) {
      eph_n = r.I32();
      const std::uint32_t p = r.U32();
      eph_p = p == 1 ? astro::TablePrecision::kSingle : astro::TablePrecision::kDouble;
      ok = r.ok() && eph_n >= 1 && p <= 1 &&
           r.Values((static_cast<std::size_t>(eph_n) + 1) * 9, eph_p, &eph_values);
      for (const double v : eph_values) ok = ok && std::isfinite(v);
      file_bytes[0] = static_cast<std::size_t>(bytes);
      seen |= 8u;
    } else if (tag == kGains) {
      gain_n = r.I32();
      gain_step = r.F64();
      const std::uint32_t p = r.U32();
      gain_p = p == 1 ? astro::TablePrecision::kSingle : astro::TablePrecision::kDouble;
      ok = r.ok() && gain_n >= 1 && p <= 1 && gain_step > 0.0 &&
           r.Values((static_cast<std::size_t>(gain_n) + 1) * 18, gain_p, &gain_values);
      for (const double v : gain_values) ok = ok && std::isfinite(v);
      file_bytes[1] = static_cast<std::size_t>(bytes);
      seen |= 16u;
    } else if (tag == kCert) {
      cert.emplace();
      ok = ReadCertificate(r, &*cert);
      file_bytes[2] = static_cast<std::size_t>(bytes);
    } else if (tag == kGovernor) {
      ok = ReadGovernor(r, &g->kind_, &options);
      seen |= 32u;
    } else if (tag == kMission) {
      for (int k = 0; k < 6; ++k) g->mission_.deputy0[k] = r.F64();
      g->mission_.update_every_steps = r.I64();
      g->mission_.total_steps = r.I64();
      ok = r.ok() && g->mission_.deputy0.allFinite() && g->mission_.update_every_steps >= 1 &&
           g->mission_.total_steps >= 0;
      seen |= 64u;
    } else if (tag == kPredictor) {
      predictor.emplace();
      ok = ReadPredictor(r, &*predictor, &inference, &why);
      file_bytes[3] = static_cast<std::size_t>(bytes);
    } else {
      continue;  // a section this version does not know: skipped (docs/flight.md)
    }
    if (!ok || !r.done())
      return fail(name + ": " +
                  (why.empty() ? (ok ? std::string("longer than its contents")
                                     : std::string("malformed or out of range"))
                               : why));
  }
  if (!body.ok() || !body.done())
    return fail("sections: the file has bytes after its last section");
  static const char* kRequired[] = {"META", "LOOP", "ORBT", "EPHM", "GAIN", "GOVR", "MISN"};
  for (int b = 0; b < 7; ++b)
    if ((seen & (1u << b)) == 0) return fail(std::string("section ") + kRequired[b] + ": missing");
  if (gain_n != eph_n) return fail("section GAIN: its node count differs from the ephemeris'");
  if (options.tsg.verification == governor::Verification::kCertified && !cert)
    return fail("section CERT: missing, and the options verify certified");
  if (g->kind_ == GovernorKind::kLtsg && !predictor)
    return fail("section PRED: missing for an L-TSG governor");

#if defined(__cpp_exceptions)
  try {
#endif
    const astro::KeplerOrbit orbit(chief, loop.mu_km3_s2);
    auto eph = std::make_shared<const astro::ChiefEphemeris>(orbit, eph_n, eph_values, eph_p);
    if (std::abs(eph->step_s() - gain_step) > 1e-12 * gain_step)
      return fail("section GAIN: node step " + std::to_string(gain_step) +
                  " s differs from the ephemeris' " + std::to_string(eph->step_s()) + " s");
    auto gains = std::make_shared<const control::GainSchedule>(loop.gains, gain_n, eph->step_s(),
                                                               gain_values, gain_p);
    g->model_ = std::make_unique<governor::ClosedLoopModel>(loop, eph, gains);
    g->options_ = options;
    if (cert) g->certificate_ = std::make_unique<governor::TerminalCertificate>(std::move(*cert));
    if (g->kind_ == GovernorKind::kLtsg) {
      g->predictor_ = std::make_unique<learn::NetworkPredictor>(*predictor, inference);
      g->governor_ = std::make_unique<governor::HybridGovernor>(*g->model_, *g->predictor_, options,
                                                                g->certificate_.get());
    } else {
      g->governor_ =
          std::make_unique<governor::TsgGovernor>(*g->model_, options.tsg, g->certificate_.get());
    }
#if defined(__cpp_exceptions)
  } catch (const std::exception& e) {
    return fail(std::string("contents: ") + e.what());
  }
#endif

  const astro::ChiefEphemeris& e = g->model_->ephemeris();
  const control::GainSchedule& k = g->model_->gains();
  g->footprint_.push_back({"ephemeris", Detail(e.size() + 1, "nodes x 9", e.precision()),
                           file_bytes[0], e.table_bytes()});
  g->footprint_.push_back(
      {"gains", Detail(k.size() + 1, "nodes x 18", k.precision()), file_bytes[1], k.table_bytes()});
  if (g->certificate_) {
    const std::size_t n = g->certificate_->tables().radius.size();
    g->footprint_.push_back({"certificate", std::to_string(n) + " shift nodes + S, double",
                             file_bytes[2], (n + 36) * sizeof(double)});
  }
  if (predictor) {
    std::size_t mem = 0;
    std::string detail;
    for (const learn::PhaseModel& p : predictor->phases) {
      mem += WeightBytes(p.weights);
      detail += (detail.empty() ? "" : ", ") + std::string(learn::ToString(p.spec.kind)) + " " +
                learn::ToString(p.weights.architecture) + " h " + std::to_string(p.weights.hidden) +
                " w " + std::to_string(p.spec.window);
    }
    g->footprint_.push_back({"network", detail, file_bytes[3], mem});
  }
  g->footprint_.push_back({"file", "header, options, mission", size, 0});
  return g;
}

}  // namespace ltsg::flight
