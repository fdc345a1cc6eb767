// SPDX-License-Identifier: MIT
// A family of orbits (docs/learning.md, "One model for a family of orbits"): a base scenario,
// which gives everything but the Chief's orbit, and ranges of the Chief's elements. Its members
// are scenarios drawn from it by seed and index; a family model flies any of them.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "ltsg/config/scenario.hpp"
#include "ltsg/learn/predictor_model.hpp"

namespace ltsg::config {

struct Family {
  std::string source;  ///< the family file
  std::string description;
  std::string scenario_path;  ///< family.scenario, resolved against the family file's directory
  std::string scenario_text;  ///< the base scenario's text
  Scenario base;
  /// Name, hash, the base's loop hash, the central body and the ranges (what model.json keeps).
  learn::OrbitFamily orbits;
  std::string canonical;  ///< the text orbits.hash is the SHA-256 of
};

/// The keys of a family file before its base scenario is read: family.scenario as written.
/// Throws InputError naming `source` and the key.
std::string FamilyScenarioKey(std::string_view text, const std::string& source);

/// Parses a family file (TOML, table [family]) with its base scenario's text. Every key is checked
/// (ranges ordered, finite, within the element's domain; angles in degrees, [lo, hi] with
/// hi - lo <= 360). The base must give the Deputy's start relative to the Chief (dr_vnb_km or
/// dr_lvlh_km), since the Chief's orbit changes. Throws InputError naming the file and the key.
Family ParseFamily(std::string_view text,
                   const std::string& source,
                   std::string_view scenario_text,
                   const std::string& scenario_path);

/// True when a TOML text has a [family] table (a family file rather than a scenario).
bool IsFamilyText(std::string_view text);

/// The Chief elements of member `index` of `seed`: each element uniform in its range (perigee
/// altitude, eccentricity, inclination, RAAN, argument of perigee, true anomaly at t = 0).
astro::OrbitalElements SampleOrbit(const Family& family, std::uint64_t seed, std::uint64_t index);

/// The base scenario on `chief`, named `name`.
Scenario MemberScenario(const Family& family,
                        const astro::OrbitalElements& chief,
                        const std::string& name);

/// "" when `sc` is in the family's reach: the same loop hash and its Chief inside every range;
/// else the reason (the key or element, its value and the range).
std::string WhyOutside(const learn::OrbitFamily& family, const Scenario& sc);

}  // namespace ltsg::config
