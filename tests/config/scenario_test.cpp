// SPDX-License-Identifier: MIT
#include "ltsg/config/scenario.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>

#include "ltsg/astro/frames.hpp"
#include "ltsg/astro/orbital_elements.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::config {

// The run-time options a scenario implies live in run (scenario_options.hpp).
using run::GovernorModelOf;
using run::MissionOptionsOf;
// Reading the file is io's (config_files.hpp).
using io::LoadScenario;
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string Leo() { return ReadFile(testing::SourcePath("scenarios/leo.toml")); }

// Replaces the first line that starts with `key =` by `replacement` (or deletes it if empty).
std::string WithLine(std::string text, const std::string& key, const std::string& replacement) {
  const std::string needle = key + " = ";
  std::size_t pos = 0;
  while (pos < text.size() && text.compare(pos, needle.size(), needle) != 0) {
    pos = text.find('\n', pos);
    if (pos == std::string::npos) break;
    ++pos;
  }
  EXPECT_TRUE(pos != std::string::npos && pos < text.size()) << key;
  if (pos == std::string::npos || pos >= text.size()) return text;
  const std::size_t end = text.find('\n', pos);
  return text.replace(pos, end == std::string::npos ? std::string::npos : end - pos, replacement);
}

// Expects ParseScenario to throw an InputError whose message names the file and `field`.
void ExpectInputError(const std::string& text,
                      const std::string& field,
                      const std::string& reason,
                      const std::vector<std::string>& overrides = {}) {
  try {
    ParseScenario(text, "test.toml", overrides);
    FAIL() << "no error for " << field;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("test.toml"), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what;
    EXPECT_EQ(e.code(), ExitCode::kInput);
  }
}

TEST(ScenarioConfig, ShippedScenariosLoadWithThePaperValues) {
  const Scenario leo = LoadScenario(testing::SourcePath("scenarios/leo.toml"));
  EXPECT_EQ(leo.name, "leo");
  EXPECT_DOUBLE_EQ(leo.chief.a_km, 6798.281637);
  EXPECT_DOUBLE_EQ(leo.closed_loop.constraints.u_max_km_s2, 5e-4);
  EXPECT_NEAR(leo.closed_loop.constraints.cone_half_angle_rad, 20.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(leo.mission.update_every_steps, 10);
  EXPECT_EQ(leo.hash.size(), 64u);
  const Scenario mol = LoadScenario(testing::SourcePath("scenarios/molniya.toml"));
  EXPECT_EQ(mol.mission.update_every_steps, 1);
  EXPECT_DOUBLE_EQ(mol.chief.e, 0.74);
  const Scenario strict = LoadScenario(testing::SourcePath("scenarios/leo_strict_docking.toml"));
  EXPECT_DOUBLE_EQ(strict.closed_loop.constraints.g2_1_s, 0.002);
  EXPECT_DOUBLE_EQ(strict.tsg.tolerance_s, 1e-5);
}

TEST(ScenarioConfig, ResolvedTomlRoundTripsToTheSameHash) {
  const Scenario a = ParseScenario(Leo(), "a.toml");
  const Scenario b = ParseScenario(a.resolved_toml, "b.toml");
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.resolved_toml, b.resolved_toml);
  EXPECT_NE(a.resolved_toml.find("initial_search_step_s = 0.1"), std::string::npos);  // default
}

// The LEO file with its start replaced by `start` (TOML lines inside [deputy]).
std::string LeoStartingAt(const std::string& start) {
  return WithLine(WithLine(Leo(), "dr_eci_km", start), "dv_eci_km_s", "");
}

std::string Vec(const Vector3& x) {
  return fmt::format("[{:.17g}, {:.17g}, {:.17g}]", x[0], x[1], x[2]);
}

// A start given in VNB, LVLH or elements flies the ECI start it makes: the same as the shipped
// ECI start to rounding, and its resolved scenario (ECI, the given form as a comment) parses to
// the same hash.
TEST(ScenarioConfig, StartsInVnbLvlhAndElementsMakeTheEciStart) {
  const Scenario eci = ParseScenario(Leo(), "leo.toml");
  const double mu = eci.closed_loop.mu_km3_s2;
  const State chief = astro::ElementsToState(eci.chief, mu);
  State deputy;
  deputy << chief.head<3>() + eci.deputy_mean.dr_eci_km,
      chief.tail<3>() + eci.deputy_mean.dv_eci_km_s;
  const State vnb = astro::ToRotatingVnb(chief, deputy, mu);
  const State lvlh = astro::ToRotatingLvlh(chief, deputy);
  const astro::OrbitalElements el = astro::StateToElements(deputy, mu);
  const std::vector<std::pair<std::string, std::string>> forms = {
      {"vnb",
       fmt::format("dr_vnb_km = {}\ndv_vnb_km_s = {}", Vec(vnb.head<3>()), Vec(vnb.tail<3>()))},
      {"lvlh",
       fmt::format("dr_lvlh_km = {}\ndv_lvlh_km_s = {}", Vec(lvlh.head<3>()), Vec(lvlh.tail<3>()))},
      {"elements", fmt::format("elements = {{ a_km = {:.17g}, e = {:.17g}, i_rad = {:.17g}, "
                               "raan_rad = {:.17g}, argp_rad = {:.17g}, nu0_rad = {:.17g} }}",
                               el.a_km, el.e, el.i_rad, el.raan_rad, el.argp_rad, el.nu_rad)}};
  for (const auto& [form, lines] : forms) {
    const Scenario s = ParseScenario(LeoStartingAt(lines), "user.toml");
    EXPECT_EQ(s.start_form, form);
    EXPECT_LT((s.deputy_mean.dr_eci_km - eci.deputy_mean.dr_eci_km).norm(), 1e-8) << form;
    EXPECT_LT((s.deputy_mean.dv_eci_km_s - eci.deputy_mean.dv_eci_km_s).norm(), 1e-11) << form;
    EXPECT_NE(s.resolved_toml.find("dr_eci_km = ["), std::string::npos) << s.resolved_toml;
    EXPECT_NE(s.resolved_toml.find("# given, made dr_eci_km and dv_eci_km_s: "), std::string::npos);
    const Scenario again = ParseScenario(s.resolved_toml, "config.toml");
    EXPECT_EQ(again.start_form, "eci");
    EXPECT_EQ(again.hash, s.hash) << form;
    EXPECT_EQ(again.deputy_mean.dr_eci_km, s.deputy_mean.dr_eci_km) << form;
  }
  // The ECI file's resolved text has no comment and no other form.
  EXPECT_EQ(eci.resolved_toml.find("given"), std::string::npos);
  EXPECT_EQ(eci.resolved_toml.find("vnb"), std::string::npos);
}

// "20 km behind, 1 km below" in VNB on an orbit in no scenario file: behind along -v, below
// radially, and the start lies in the -V-bar cone.
TEST(ScenarioConfig, AVnbStartIsBehindAndBelowOnAnyOrbit) {
  std::string text = WithLine(Leo(), "a_km", "a_km = 7078.0");
  text = WithLine(text, "e", "e = 0.012");
  text = WithLine(text, "i_rad", "i_rad = 1.7209");
  const Scenario s =
      ParseScenario(WithLine(WithLine(text, "dr_eci_km", "dr_vnb_km = [-20.0, 0.0, -1.0]"),
                             "dv_eci_km_s", "dv_vnb_km_s = [0.01, 0.0, 0.0]"),
                    "mine.toml");
  const State chief = astro::ElementsToState(s.chief, s.closed_loop.mu_km3_s2);
  const Vector3 v = chief.tail<3>().normalized();
  const Vector3 up = chief.head<3>().normalized();
  EXPECT_NEAR(s.deputy_mean.dr_eci_km.dot(v), -20.0, 1e-9);
  EXPECT_NEAR(s.deputy_mean.dr_eci_km.norm(), std::sqrt(401.0), 1e-9);
  EXPECT_LT(s.deputy_mean.dr_eci_km.dot(up), -0.9);
}

// A dispersion in VNB: in the scenario and its hash only when given (every earlier hash stays),
// given as a pair.
TEST(ScenarioConfig, VnbDispersionSigmasAreHashedOnlyWhenGiven) {
  const Scenario plain = ParseScenario(Leo(), "leo.toml");
  EXPECT_FALSE(plain.dispersion.in_vnb);
  EXPECT_EQ(plain.resolved_toml.find("sigma_vnb"), std::string::npos);
  const Scenario vnb = ParseScenario(Leo(), "leo.toml",
                                     {"dispersion.position_sigma_vnb_km=[1.0, 0.1, 0.2]",
                                      "dispersion.velocity_sigma_vnb_km_s=[1e-4, 0.0, 1e-4]"});
  EXPECT_TRUE(vnb.dispersion.in_vnb);
  EXPECT_EQ(vnb.dispersion.position_sigma_vnb_km, Vector3(1.0, 0.1, 0.2));
  EXPECT_NE(vnb.hash, plain.hash);
  EXPECT_EQ(ParseScenario(vnb.resolved_toml, "config.toml").hash, vnb.hash);
  ExpectInputError(Leo(), "dispersion.velocity_sigma_vnb_km_s", "needs both",
                   {"dispersion.position_sigma_vnb_km=[1.0, 0.1, 0.2]"});
  ExpectInputError(Leo(), "dispersion.position_sigma_vnb_km", "= [-1.0, 0.1, 0.2]",
                   {"dispersion.position_sigma_vnb_km=[-1.0, 0.1, 0.2]",
                    "dispersion.velocity_sigma_vnb_km_s=[0.0, 0.0, 0.0]"});
}

TEST(ScenarioConfig, TheStartIsGivenInExactlyOneWholeForm) {
  ExpectInputError(
      WithLine(Leo(), "dr_eci_km", "dr_eci_km = [1.0, 2.0, 3.0]\ndr_vnb_km = [-20.0, 0.0, 0.0]"),
      "deputy.dr_vnb_km", "given twice, in ECI and in VNB");
  ExpectInputError(LeoStartingAt("dr_vnb_km = [-20.0, 0.0, 0.0]"), "deputy.dv_vnb_km_s",
                   "a start in VNB needs deputy.dr_vnb_km, deputy.dv_vnb_km_s");
  ExpectInputError(LeoStartingAt(""), "deputy.dr_eci_km",
                   "missing required key: the Deputy's start");
  ExpectInputError(LeoStartingAt("elements = { a_km = 6800.0, e = 0.001 }"),
                   "deputy.elements.i_rad", "a start in elements needs");
  ExpectInputError(
      LeoStartingAt("elements = { a_km = 6800.0, e = 1.5, i_rad = 0.9, raan_rad = 0.0, "
                    "argp_rad = 0.0, nu0_rad = 0.0 }"),
      "deputy.elements.e", "= 1.5");
  // A --set of another form replaces the file's start; both forms set is a conflict.
  ExpectInputError(Leo(), "deputy.dv_vnb_km_s", "a start in VNB needs",
                   {"deputy.dr_vnb_km=[-20.0, 0.0, 0.0]"});
  const Scenario over =
      ParseScenario(Leo(), "test.toml",
                    {"deputy.dr_vnb_km=[-20.0, 0.0, -1.0]", "deputy.dv_vnb_km_s=[0.0, 0.0, 0.0]"});
  EXPECT_EQ(over.start_form, "vnb");
  EXPECT_NEAR(over.deputy_mean.dr_eci_km.norm(), std::sqrt(401.0), 1e-9);
  ExpectInputError(Leo(), "deputy.dr_vnb_km", "given twice",
                   {"deputy.dr_eci_km=[1.0, 2.0, 3.0]", "deputy.dr_vnb_km=[-20.0, 0.0, 0.0]"});
}

TEST(ScenarioConfig, SyntaxErrorNamesTheLine) {
  ExpectInputError(Leo() + "\n[broken\n", "", "TOML syntax error at line");
}

TEST(ScenarioConfig, EmptyFileIsRejected) { ExpectInputError("  \n\n", "", "empty"); }

TEST(ScenarioConfig, MissingFileAndDirectoryAreRejected) {
  try {
    LoadScenario("/nonexistent/leo.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/leo.toml: no such file"), std::string::npos);
  }
  try {
    LoadScenario(testing::SourcePath("scenarios"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos);
  }
}

TEST(ScenarioConfig, UnknownKeySuggestsTheCloseMatch) {
  ExpectInputError(WithLine(Leo(), "tolerance_s", "tolerence_s = 1e-3"), "governor.tolerence_s",
                   "did you mean 'governor.tolerance_s'");
  ExpectInputError(Leo() + "\n[extra]\nfoo = 1\n", "extra", "unknown key");
}

TEST(ScenarioConfig, MissingRequiredKeyIsNamed) {
  ExpectInputError(WithLine(Leo(), "dt_s", ""), "controller.dt_s", "missing required key");
}

TEST(ScenarioConfig, WrongTypeIsNamed) {
  ExpectInputError(WithLine(Leo(), "dt_s", "dt_s = \"one\""), "controller.dt_s",
                   "expected a float, got a string");
  ExpectInputError(WithLine(Leo(), "max_iterations", "max_iterations = 30.5"),
                   "governor.max_iterations", "expected an integer");
  ExpectInputError(WithLine(Leo(), "dr_eci_km", "dr_eci_km = [1.0, 2.0]"), "deputy.dr_eci_km",
                   "expected 3 entries, got 2");
  ExpectInputError(Leo() + "\n[chief.sub]\nx = 1\n", "chief.sub", "unknown key");
}

TEST(ScenarioConfig, NanAndInfAreRejected) {
  ExpectInputError(WithLine(Leo(), "a_km", "a_km = nan"), "chief.a_km", "must be finite");
  ExpectInputError(WithLine(Leo(), "u_max_km_s2", "u_max_km_s2 = inf"), "deputy.u_max_km_s2",
                   "must be finite");
  ExpectInputError(WithLine(Leo(), "dv_eci_km_s", "dv_eci_km_s = [0.0, -inf, 0.0]"),
                   "deputy.dv_eci_km_s[1]", "must be finite");
}

TEST(ScenarioConfig, OutOfRangeValuesAreRejected) {
  ExpectInputError(WithLine(Leo(), "dt_s", "dt_s = 0.0"), "controller.dt_s", "must be > 0");
  ExpectInputError(WithLine(Leo(), "dt_s", "dt_s = -1.0"), "controller.dt_s", "must be > 0");
  ExpectInputError(WithLine(Leo(), "cone_half_angle_deg", "cone_half_angle_deg = 90.0"),
                   "constraints.cone_half_angle_deg", "must be in (0, 90)");
  ExpectInputError(WithLine(Leo(), "cone_half_angle_deg", "cone_half_angle_deg = 0"),
                   "constraints.cone_half_angle_deg", "must be in (0, 90)");
  ExpectInputError(WithLine(Leo(), "e", "e = 1.2"), "chief.e", "must be in [0, 0.99]");
  ExpectInputError(WithLine(Leo(), "approach", "approach = \"sideways\""), "constraints.approach",
                   "must be one of");
  ExpectInputError(WithLine(Leo(), "update_period_s", "update_period_s = 2.5"),
                   "governor.update_period_s", "integer multiple of controller.dt_s");
}

TEST(ScenarioConfig, OverridesAreValidatedLikeTheFile) {
  const Scenario s = ParseScenario(Leo(), "test.toml",
                                   {"governor.tolerance_s=1e-5", "constraints.approach=+vbar"});
  EXPECT_DOUBLE_EQ(s.tsg.tolerance_s, 1e-5);
  EXPECT_EQ(s.closed_loop.constraints.approach, constraints::ApproachSide::kPlusVbar);
  EXPECT_NE(s.resolved_toml.find("tolerance_s = 1e-05"), std::string::npos) << s.resolved_toml;
  EXPECT_NE(s.hash, ParseScenario(Leo(), "test.toml").hash);
  ExpectInputError(Leo(), "governor.tolerance_s", "--set governor.tolerance_s",
                   {"governor.tolerance_s=-1"});
  ExpectInputError(Leo(), "governor.tolerance_s", "expected a float", {"governor.tolerance_s=abc"});
  ExpectInputError(Leo(), "governor.tolerence_s", "did you mean", {"governor.tolerence_s=1"});
  ExpectInputError(Leo(), "governor", "expected KEY=VALUE", {"governor"});
}

TEST(ScenarioConfig, EveryKeyIsDocumented) {
  const auto keys = ScenarioKeys();
  EXPECT_GT(keys.size(), 30u);
  for (const auto& k : keys) {
    EXPECT_FALSE(k.description.empty()) << k.path;
    EXPECT_EQ(k.required || k.start_form || k.when_given, k.default_value.empty()) << k.path;
  }
}

// Defaults come from the Scenario struct (the library's, two marked exceptions); required keys
// have none, and a file that omits an optional key flies its default.
TEST(ScenarioConfig, DefaultsComeFromTheScenarioStructAndRequiredKeysHaveNone) {
  std::map<std::string, ScenarioKey> keys;
  for (const auto& k : ScenarioKeys()) keys[k.path] = k;
  for (const char* required : {"scenario.name", "chief.a_km", "constraints.cone_half_angle_deg",
                               "governor.update_period_s"})
    EXPECT_TRUE(keys.at(required).required) << required;
  EXPECT_TRUE(keys.at("deputy.dr_eci_km").start_form);
  // One default for the library and the scenario: auto (certified with a certificate, which a
  // scenario always builds).
  EXPECT_EQ(keys.at("governor.verification").default_value, "\"auto\"");
  EXPECT_EQ(governor::TsgOptions{}.verification, governor::Verification::kAuto);
  EXPECT_EQ(keys.at("faults.reanchor_every_s").default_value, "60.0");
  EXPECT_EQ(keys.at("governor.tolerance_s").default_value, "0.001");
  EXPECT_EQ(keys.at("controller.q_diag").default_value, "[10.0, 10.0, 10.0, 1.0, 1.0, 1.0]");
  EXPECT_EQ(keys.at("learning.window_far").default_value, "1");
  const Scenario s = ParseScenario(Leo(), "test.toml");
  const Scenario defaults{};
  EXPECT_EQ(s.tsg.max_iterations, defaults.tsg.max_iterations);
  EXPECT_EQ(s.mission.faults.reanchor_every_s, 60.0);
  EXPECT_EQ(s.tsg.verification, governor::Verification::kCertified);
}

TEST(ScenarioConfig, FaultsAreParsedValidatedAndKeptOutOfTheModelHash) {
  const Scenario nominal = ParseScenario(Leo(), "test.toml");
  EXPECT_FALSE(nominal.has_faults());
  EXPECT_FALSE(nominal.mission.faults.PlantFaulty());
  const Scenario s = ParseScenario(
      Leo(), "test.toml",
      {"faults.j2=true", "faults.nav_position_sigma_km=1e-3", "faults.thrust_misalignment_deg=1.0",
       "faults.actuation_delay_steps=1", "faults.tighten_cone_deg=1.0"});
  EXPECT_TRUE(s.mission.faults.j2);
  EXPECT_DOUBLE_EQ(s.mission.faults.nav_position_sigma_km, 1e-3);
  EXPECT_EQ(s.mission.faults.actuation_delay_steps, 1);
  EXPECT_TRUE(s.has_faults());
  EXPECT_EQ(s.hash, nominal.hash);  // models and datasets stay valid under faults
  EXPECT_NE(s.faults_hash, ParseScenario(Leo(), "test.toml", {"faults.j2=true"}).faults_hash);
  // The governor verifies with the tightened cone; the scenario keeps its own.
  const governor::ClosedLoopModel& base = testing::ShippedModel("leo");
  const governor::ClosedLoopModel gm = GovernorModelOf(s, base);
  EXPECT_NEAR(gm.options().constraints.cone_half_angle_rad,
              base.options().constraints.cone_half_angle_rad - std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(MissionOptionsOf(s, 1, 3).judge_constraints->cone_half_angle_rad,
            s.closed_loop.constraints.cone_half_angle_rad);
  ExpectInputError(Leo(), "faults.thrust_scale", "must be in [0.5, 1.5]",
                   {"faults.thrust_scale=2.0"});
  ExpectInputError(Leo(), "faults.actuation_delay_steps", "must be in [0, 1]",
                   {"faults.actuation_delay_steps=2"});
  ExpectInputError(Leo(), "faults.nav_position_sigma_km", "must be >= 0",
                   {"faults.nav_position_sigma_km=-1e-3"});
  ExpectInputError(Leo(), "faults.tighten_cone_deg", "below constraints.cone_half_angle_deg",
                   {"faults.tighten_cone_deg=20.0"});
  // A position margin whose eroded cone misses the shrunk contact ball: docking impossible
  // (LEO: 3 m at 19 deg puts the apex 9.2 m out, the contact radius is 7 m; the mission stalls).
  ExpectInputError(Leo(), "faults.tighten_position_km", "docking is impossible",
                   {"faults.tighten_cone_deg=1.0", "faults.tighten_position_km=3e-3"});
  EXPECT_NO_THROW(ParseScenario(
      Leo(), "leo.toml", {"faults.tighten_cone_deg=1.0", "faults.tighten_position_km=2e-3"}));
  ExpectInputError(Leo(), "faults.j2", "expected a boolean", {"faults.j2=3"});
  ExpectInputError(Leo(), "faults.nav_velocity_sigma_km_s", "finite",
                   {"faults.nav_velocity_sigma_km_s=nan"});
}

}  // namespace
}  // namespace ltsg::config
