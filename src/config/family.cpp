// SPDX-License-Identifier: MIT
#include "ltsg/config/family.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <vector>

#include "config/toml_internal.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/common/random.hpp"
#include "ltsg/digest/sha256.hpp"

namespace ltsg::config {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::uint64_t kOrbitStream = 0x6f72626974ULL;  // "orbit": not a run's stream

const std::set<std::string>& FamilyKeys() {
  static const std::set<std::string> keys = {
      "name",         "description",     "scenario", "perigee_altitude_km",
      "eccentricity", "inclination_deg", "raan_deg", "argp_deg",
      "nu0_deg"};
  return keys;
}

const toml::table& FamilyTable(const toml::table& root, const std::string& source) {
  for (auto&& [key, node] : root)
    if (key.str() != "family")
      throw InputError(source, std::string(key.str()),
                       "unknown table: a family file holds [family] only (docs/learning.md)");
  const toml::table* f = root["family"].as_table();
  if (f == nullptr) throw InputError(source, "family", "missing table [family]");
  for (auto&& [key, node] : *f)
    if (FamilyKeys().count(std::string(key.str())) == 0)
      throw InputError(source, "family." + std::string(key.str()), "unknown key");
  return *f;
}

std::string Str(const toml::table& f, const std::string& source, const char* key, bool required) {
  const toml::node* n = f.get(key);
  if (n == nullptr) {
    if (required) throw InputError(source, std::string("family.") + key, "missing required key");
    return "";
  }
  const auto* s = n->as_string();
  if (s == nullptr) throw InputError(source, std::string("family.") + key, "expected a string");
  return std::string(s->get());
}

// [lo, hi] in the key's unit; `domain_lo`, `domain_hi` bound both.
learn::ElementRange Range(const toml::table& f,
                          const std::string& source,
                          const char* key,
                          bool required,
                          learn::ElementRange fallback,
                          double domain_lo,
                          double domain_hi,
                          bool upper_open = false) {
  const std::string path = std::string("family.") + key;
  const toml::node* n = f.get(key);
  if (n == nullptr) {
    if (required) throw InputError(source, path, "missing required key ([lo, hi])");
    return fallback;
  }
  const toml::array* a = n->as_array();
  if (a == nullptr || a->size() != 2) throw InputError(source, path, "expected [lo, hi]");
  double v[2];
  for (std::size_t i = 0; i < 2; ++i) {
    const toml::node* e = a->get(i);
    if (const auto* d = e->as_floating_point())
      v[i] = d->get();
    else if (const auto* k = e->as_integer())
      v[i] = static_cast<double>(k->get());
    else
      throw InputError(source, fmt::format("{}[{}]", path, i), "expected a number");
    if (!std::isfinite(v[i]))
      throw InputError(source, fmt::format("{}[{}]", path, i), "not finite");
  }
  if (!(v[0] <= v[1]))
    throw InputError(source, path, fmt::format("[{}, {}]: lo must be <= hi", v[0], v[1]));
  if (v[0] < domain_lo || v[1] > domain_hi || (upper_open && v[1] >= domain_hi))
    throw InputError(source, path,
                     fmt::format("[{}, {}]: outside [{}, {}{}", v[0], v[1], domain_lo, domain_hi,
                                 upper_open ? ")" : "]"));
  return {v[0], v[1]};
}

std::string Canonical(const learn::OrbitFamily& o) {
  auto r = [](const char* key, const learn::ElementRange& e) {
    return fmt::format("{} = [{:.17g}, {:.17g}]\n", key, e.lo, e.hi);
  };
  return fmt::format("# ltsg orbit family\nname = \"{}\"\nloop_hash = \"{}\"\n", o.name,
                     o.loop_hash) +
         fmt::format("mu_km3_s2 = {:.17g}\nbody_radius_km = {:.17g}\n", o.mu_km3_s2,
                     o.body_radius_km) +
         r("perigee_altitude_km", o.perigee_altitude_km) + r("eccentricity", o.eccentricity) +
         r("inclination_rad", o.inclination_rad) + r("raan_rad", o.raan_rad) +
         r("argp_rad", o.argp_rad) + r("nu0_rad", o.nu0_rad);
}

}  // namespace

bool IsFamilyText(std::string_view text) {
  try {
    const toml::table root = toml::parse(text);
    return root["family"].as_table() != nullptr;
  } catch (const toml::parse_error&) {
    return false;
  }
}

std::string FamilyScenarioKey(std::string_view text, const std::string& source) {
  const toml::table root = internal::ParseToml(text, source);
  return Str(FamilyTable(root, source), source, "scenario", true);
}

Family ParseFamily(std::string_view text,
                   const std::string& source,
                   std::string_view scenario_text,
                   const std::string& scenario_path) {
  const toml::table root = internal::ParseToml(text, source);
  const toml::table& f = FamilyTable(root, source);
  Family fam;
  fam.source = source;
  fam.orbits.name = Str(f, source, "name", true);
  if (fam.orbits.name.empty() || fam.orbits.name.find_first_of("/\\ \t\n\"") != std::string::npos)
    throw InputError(source, "family.name", "must be a non-empty word (no spaces, quotes or /)");
  fam.description = Str(f, source, "description", false);
  fam.scenario_path = scenario_path;
  fam.scenario_text = std::string(scenario_text);
  fam.base = ParseScenario(scenario_text, scenario_path);
  if (fam.base.start_form != "vnb" && fam.base.start_form != "lvlh")
    throw InputError(source, "family.scenario",
                     fmt::format("{} gives the Deputy's start as {}: a family needs a start "
                                 "relative to the Chief (deputy.dr_vnb_km or deputy.dr_lvlh_km), "
                                 "since the Chief's orbit changes",
                                 scenario_path, fam.base.start_form));
  learn::OrbitFamily& o = fam.orbits;
  o.loop_hash = fam.base.loop_hash;
  o.mu_km3_s2 = fam.base.closed_loop.mu_km3_s2;
  o.body_radius_km = fam.base.body_radius_km;
  o.perigee_altitude_km = Range(f, source, "perigee_altitude_km", true, {}, 0.0, 1e6);
  o.eccentricity = Range(f, source, "eccentricity", true, {}, 0.0, 1.0, true);
  const learn::ElementRange i =
      Range(f, source, "inclination_deg", false, {0.0, 180.0}, 0.0, 180.0);
  o.inclination_rad = {i.lo * kDeg, i.hi * kDeg};
  const auto angle = [&](const char* key) {
    const learn::ElementRange a = Range(f, source, key, false, {0.0, 360.0}, -360.0, 720.0);
    if (a.hi - a.lo > 360.0)
      throw InputError(source, std::string("family.") + key, "spans more than 360 deg");
    return learn::ElementRange{a.lo * kDeg, a.hi * kDeg};
  };
  o.raan_rad = angle("raan_deg");
  o.argp_rad = angle("argp_deg");
  o.nu0_rad = angle("nu0_deg");
  fam.canonical = Canonical(o);
  o.hash = digest::Sha256Hex(fam.canonical);
  // Every member must be a valid scenario: try the corners that bound the perigee and apogee.
  for (const double hp : {o.perigee_altitude_km.lo, o.perigee_altitude_km.hi})
    for (const double e : {o.eccentricity.lo, o.eccentricity.hi}) {
      astro::OrbitalElements c = fam.base.chief;
      c.a_km = (o.body_radius_km + hp) / (1.0 - e);
      c.e = e;
      try {
        (void)MemberScenario(fam, c, o.name + "-corner");
      } catch (const InputError& err) {
        throw InputError(source, "family.perigee_altitude_km",
                         fmt::format("the member at perigee altitude {} km, e = {} is not a "
                                     "valid scenario: {}",
                                     hp, e, err.what()));
      }
    }
  return fam;
}

astro::OrbitalElements SampleOrbit(const Family& family, std::uint64_t seed, std::uint64_t index) {
  Random rng(seed ^ kOrbitStream, index);
  const learn::OrbitFamily& o = family.orbits;
  const auto u = [&](const learn::ElementRange& r) { return r.lo + rng.Uniform() * (r.hi - r.lo); };
  astro::OrbitalElements c;
  const double hp = u(o.perigee_altitude_km);
  c.e = u(o.eccentricity);
  c.a_km = (o.body_radius_km + hp) / (1.0 - c.e);
  c.i_rad = u(o.inclination_rad);
  c.raan_rad = u(o.raan_rad);
  c.argp_rad = u(o.argp_rad);
  c.nu_rad = u(o.nu0_rad);
  return c;
}

Scenario MemberScenario(const Family& family,
                        const astro::OrbitalElements& chief,
                        const std::string& name) {
  const auto set = [](const char* key, double v) { return fmt::format("{}={:.17g}", key, v); };
  std::vector<std::string> overrides = {set("chief.a_km", chief.a_km),
                                        set("chief.e", chief.e),
                                        set("chief.i_rad", chief.i_rad),
                                        set("chief.raan_rad", chief.raan_rad),
                                        set("chief.argp_rad", chief.argp_rad),
                                        set("chief.nu0_rad", chief.nu_rad),
                                        fmt::format("scenario.name=\"{}\"", name)};
  return ParseScenario(family.scenario_text, family.scenario_path, overrides);
}

std::string WhyOutside(const learn::OrbitFamily& family, const Scenario& sc) {
  if (sc.loop_hash != family.loop_hash)
    return fmt::format(
        "the scenario's controller, constraints, governor or thrust differ from the family's "
        "base (loop hash {} against {})",
        sc.loop_hash.substr(0, 12), family.loop_hash.substr(0, 12));
  const astro::OrbitalElements& c = sc.chief;
  const auto in = [](const char* what, double x, const learn::ElementRange& r, double scale,
                     const char* unit) -> std::string {
    if (x >= r.lo && x <= r.hi) return "";
    return fmt::format("the Chief's {} {:.6g}{} is outside the family's [{:.6g}, {:.6g}]{}", what,
                       x * scale, unit, r.lo * scale, r.hi * scale, unit);
  };
  const auto angle = [](const char* what, double x, const learn::ElementRange& r) -> std::string {
    const double two_pi = 2.0 * std::numbers::pi;
    if (r.hi - r.lo >= two_pi - 1e-12) return "";
    const double w = x - two_pi * std::floor((x - r.lo) / two_pi);  // in [lo, lo + 2 pi)
    if (w <= r.hi) return "";
    return fmt::format("the Chief's {} {:.4f} deg is outside the family's [{:.4f}, {:.4f}] deg",
                       what, x / kDeg, r.lo / kDeg, r.hi / kDeg);
  };
  const double hp = c.a_km * (1.0 - c.e) - family.body_radius_km;
  for (const std::string& why :
       {in("perigee altitude", hp, family.perigee_altitude_km, 1.0, " km"),
        in("eccentricity", c.e, family.eccentricity, 1.0, ""),
        in("inclination", c.i_rad, family.inclination_rad, 1.0 / kDeg, " deg"),
        angle("RAAN", c.raan_rad, family.raan_rad),
        angle("argument of perigee", c.argp_rad, family.argp_rad),
        angle("true anomaly at t = 0", c.nu_rad, family.nu0_rad)})
    if (!why.empty()) return why;
  return "";
}

}  // namespace ltsg::config
