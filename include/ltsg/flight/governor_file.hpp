// SPDX-License-Identifier: MIT
// The governor file (gov.bin, docs/flight.md "The governor file"): everything a flight governor
// needs, written offline by `ltsg export-governor` and loaded on board without solving a DARE,
// building a certificate or reading a scenario. One versioned, CRC-32-checked little-endian
// binary: the closed-loop tables, the certificate, the options and, for the L-TSG, the network.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ltsg/astro/ephemeris.hpp"
#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/governor/hybrid_governor.hpp"
#include "ltsg/governor/shift_governor.hpp"
#include "ltsg/learn/network_predictor.hpp"
#include "ltsg/learn/predictor_model.hpp"

namespace ltsg::flight {

inline constexpr std::uint32_t kGovernorFileVersion = 1;

enum class GovernorKind : std::uint32_t { kTsg = 0, kLtsg = 1 };
const char* ToString(GovernorKind k);  ///< "tsg", "ltsg"

/// A mission to replay the file's decisions with (tests, the C example): the scenario's nominal
/// start, its update period and duration. Not needed to fly.
struct ReferenceMission {
  State deputy0 = State::Zero();  ///< Deputy ECI at step 0, km and km/s
  long update_every_steps = 10;   ///< P_TSG / dt
  long total_steps = 0;           ///< steps of the mission (duration / dt, rounded up)
};

/// What export-governor writes, besides the model and its certificate.
struct GovernorFileSettings {
  std::string scenario_name;
  std::string scenario_hash;
  std::string model_name;  ///< the predictor's (L-TSG), "" for the TSG
  GovernorKind kind = GovernorKind::kTsg;
  governor::HybridOptions options;  ///< `tsg` for both kinds; the rule for the L-TSG
  const learn::PredictorModel* predictor = nullptr;  ///< required for the L-TSG
  learn::Precision inference_precision = learn::Precision::kDouble;
  /// Run the portable LSTM kernel on every target (decisions equal across targets) instead of
  /// the widest the CPU has (x86-64 AVX2/AVX-512 round differently: FMA).
  bool portable_inference = false;
  ReferenceMission mission;
};

/// One table's share of the file and of the loaded governor's memory.
struct FootprintRow {
  std::string table;   ///< "ephemeris", "gains", "certificate", "network", "options"
  std::string detail;  ///< e.g. "11157 nodes x 9 double"
  std::size_t file_bytes = 0;
  std::size_t memory_bytes = 0;  ///< held by the loaded governor (tables only)
};

/// Returns the file's bytes. Throws std::invalid_argument when the settings are inconsistent
/// (an L-TSG without a predictor, a certificate for another model).
std::vector<std::uint8_t> EncodeGovernorFile(const governor::ClosedLoopModel& model,
                                             const governor::TerminalCertificate* certificate,
                                             const GovernorFileSettings& settings);

/// A governor loaded from a file (FlightGovernor::Load): it owns its model, certificate, predictor
/// and governor, and allocates nothing after Load (Initialize aside, which writes a message when
/// infeasible).
class FlightGovernor {
 public:
  /// Parses and checks `size` bytes (magic, version, size, CRC-32, every section's length,
  /// finite values, option ranges). Returns null and writes `*error` (file part named) on any
  /// fault; throws nothing.
  static std::unique_ptr<FlightGovernor> Load(const std::uint8_t* data,
                                              std::size_t size,
                                              std::string* error);
  ~FlightGovernor();
  FlightGovernor(const FlightGovernor&) = delete;
  FlightGovernor& operator=(const FlightGovernor&) = delete;

  governor::ShiftGovernor& governor() { return *governor_; }
  const governor::ShiftGovernor& governor() const { return *governor_; }
  const governor::ClosedLoopModel& model() const { return *model_; }
  const governor::TerminalCertificate* certificate() const { return certificate_.get(); }
  GovernorKind kind() const { return kind_; }
  const governor::HybridOptions& options() const { return options_; }
  const ReferenceMission& mission() const { return mission_; }
  const std::string& scenario_name() const { return scenario_name_; }
  const std::string& scenario_hash() const { return scenario_hash_; }
  const std::string& model_name() const { return model_name_; }
  std::uint32_t crc32() const { return crc32_; }
  /// Bytes of each table in the file and in memory (what export-governor prints).
  const std::vector<FootprintRow>& footprint() const { return footprint_; }

 private:
  FlightGovernor() = default;
  GovernorKind kind_ = GovernorKind::kTsg;
  governor::HybridOptions options_;
  ReferenceMission mission_;
  std::string scenario_name_, scenario_hash_, model_name_;
  std::uint32_t crc32_ = 0;
  std::vector<FootprintRow> footprint_;
  std::unique_ptr<governor::ClosedLoopModel> model_;
  std::unique_ptr<governor::TerminalCertificate> certificate_;
  std::unique_ptr<learn::NetworkPredictor> predictor_;
  std::unique_ptr<governor::ShiftGovernor> governor_;
};

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of `size` bytes.
std::uint32_t Crc32(const std::uint8_t* data, std::size_t size);

}  // namespace ltsg::flight
