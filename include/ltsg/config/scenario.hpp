// SPDX-License-Identifier: MIT
// The scenario (README "Scenario file format"): its values and their TOML text. Every key is
// checked for type, finiteness and range, unknown keys are rejected with the closest known key,
// and the resolved configuration (defaults filled in) is canonical TOML whose SHA-256
// identifies the scenario.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ltsg/astro/epoch.hpp"
#include "ltsg/astro/orbital_elements.hpp"
#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/governor/hybrid_governor.hpp"
#include "ltsg/governor/tsg_bisection.hpp"
#include "ltsg/learn/eigen_net.hpp"
#include "ltsg/learn/features.hpp"
#include "ltsg/mpc/mpc_options.hpp"
#include "ltsg/sim/dispersion.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::config {

/// Everything a scenario file says, converted to SI-like project units (SPEC §1). The member
/// initializers are the defaults of the scenario keys (`ltsg keys`): the library's own, except
/// where marked.
struct Scenario {
  std::string source;  ///< file the scenario came from
  std::string name;
  std::string description;
  /// scenario.epoch as written ("" = none) and parsed: the calendar time of t = 0.
  std::string epoch;
  std::optional<astro::Epoch> epoch_value;
  astro::OrbitalElements chief;  ///< elements at t = 0 (nu = nu0)
  /// Radius of the central body (Earth's equatorial), km: the perigee must clear it.
  double body_radius_km = 6378.137;
  /// The Deputy's mean start, ECI: given so, or made from the form the file used.
  sim::RelativeStart deputy_mean;
  /// The form the file gave the start in: "eci", "vnb", "lvlh" or "elements" (README "The
  /// Deputy's start"); the resolved scenario holds the ECI values, so the hash does not depend on
  /// it.
  std::string start_form = "eci";
  governor::ClosedLoopOptions closed_loop;
  /// The library's options; verification "auto" (the default of both) is resolved at loading:
  /// a scenario builds its certificate, so it verifies certified (same verdicts as full,
  /// docs/certificate.md). After ParseScenario it is kFull or kCertified, never kAuto.
  governor::TsgOptions tsg;
  governor::CertificateOptions certificate;  ///< used when tsg.verification is kCertified
  double update_period_s = 10.0;             ///< P_TSG; an integer multiple of dt_s
  /// Scenario default: the fault plant re-anchors the Chief model's phase every 60 s
  /// (docs/robustness.md); the library's FaultOptions never does unless told.
  sim::MissionOptions mission = [] {
    sim::MissionOptions o;
    o.faults.reanchor_every_s = 60.0;
    return o;
  }();
  sim::DispersionOptions dispersion;
  learn::PhaseLayout phases;          ///< PA-SW: the phase models and when each is used
  governor::HybridRule hybrid;        ///< the L-TSG's rule; it verifies with `tsg`
  learn::InferenceOptions inference;  ///< the networks' precision and kernels (eigen_net.hpp)
  std::string models_dir;             ///< learning.models_dir as written ("" = default)
  /// learning.outside_family: "error" (refuse a family model outside its family) or "warn".
  std::string outside_family = "error";
  mpc::MpcOptions mpc;        ///< the MPC peer (docs/peers.md)
  std::string resolved_toml;  ///< canonical TOML of every key, defaults included
  /// SHA-256 (hex) of resolved_toml without [learning] and [faults]: what datasets and models
  /// depend on.
  std::string hash;
  /// SHA-256 (hex) of what shapes the closed loop and its constraints without the orbit: the
  /// [controller], [constraints] and [governor] sections (no verification keys), the thrust bound
  /// and the central body (chief.mu_km3_s2, chief.body_radius_km). Not the Chief's elements, the
  /// start, [mission] or [dispersion]: what a family model depends on (config/family.hpp).
  std::string loop_hash;
  /// SHA-256 (hex) of the resolved [faults] section; empty when no fault or tightening is on.
  std::string faults_hash;
  /// SHA-256 (hex) of the resolved [mpc] section (not in `hash`: no dataset or model uses it).
  std::string mpc_hash;
  bool has_faults() const { return !faults_hash.empty(); }
};

/// Parses and validates a scenario's TOML text, then applies `overrides` ("dotted.key=VALUE",
/// VALUE in TOML syntax; a bare word is taken as a string), validated exactly like the text.
/// Throws InputError naming `source`, the key and the reason for any problem. Reading the file
/// is io::LoadScenario (ltsg/io/config_files.hpp).
Scenario ParseScenario(std::string_view text,
                       const std::string& source,
                       const std::vector<std::string>& overrides = {});

/// One documented scenario key (for `ltsg keys` and the README table).
struct ScenarioKey {
  std::string path;
  std::string type;
  bool required;
  bool start_form = false;    ///< one of the Deputy's start forms: exactly one form is given
  bool when_given = false;    ///< optional without a default: absent means not used
  std::string default_value;  ///< empty when required, a start form or when_given
  std::string description;
};
std::vector<ScenarioKey> ScenarioKeys();

}  // namespace ltsg::config
