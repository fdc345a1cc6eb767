// SPDX-License-Identifier: MIT
#include "ltsg/config/family.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "ltsg/common/errors.hpp"
#include "ltsg/io/config_files.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::config {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string Read(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::string kLeoFamily = R"([family]
name = "leo_family"
scenario = "sso.toml"
perigee_altitude_km = [300.0, 2000.0]
eccentricity = [0.0, 0.005]
inclination_deg = [0.0, 180.0]
)";

Family Parse(const std::string& text, const std::string& base_text) {
  return ParseFamily(text, "fam.toml", base_text, "sso.toml");
}

std::string SsoText() { return Read(testing::SourcePath("scenarios/leo_sso.toml")); }

// The reason of the InputError `f` throws, with its file and key.
template <typename F>
std::string Refusal(F&& f, const std::string& key) {
  try {
    f();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), key) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << key;
  return "";
}

TEST(Family, ShippedFamiliesLoadWithTheirBases) {
  for (const char* name : {"families/leo.toml", "families/heo.toml"}) {
    const Family f = io::LoadFamily(testing::SourcePath(name));
    EXPECT_TRUE(io::IsFamilyFile(testing::SourcePath(name)));
    EXPECT_EQ(f.orbits.loop_hash, f.base.loop_hash) << name;
    EXPECT_EQ(f.orbits.hash.size(), 64u);
    EXPECT_TRUE(WhyOutside(f.orbits, f.base).empty()) << WhyOutside(f.orbits, f.base);
  }
  EXPECT_FALSE(io::IsFamilyFile(testing::SourcePath("scenarios/leo.toml")));
}

TEST(Family, MembersAreDrawnInsideByTheirSeedAndIndexAlone) {
  const Family f = Parse(kLeoFamily, SsoText());
  for (std::uint64_t k = 0; k < 200; ++k) {
    const astro::OrbitalElements c = SampleOrbit(f, 7, k);
    const double hp = c.a_km * (1.0 - c.e) - f.base.body_radius_km;
    ASSERT_GE(hp, 300.0);
    ASSERT_LE(hp, 2000.0);
    ASSERT_LE(c.e, 0.005);
    ASSERT_LE(c.i_rad, std::numbers::pi);
    const astro::OrbitalElements again = SampleOrbit(f, 7, k);
    ASSERT_EQ(c.a_km, again.a_km);
    ASSERT_EQ(c.nu_rad, again.nu_rad);
  }
  EXPECT_NE(SampleOrbit(f, 7, 0).a_km, SampleOrbit(f, 8, 0).a_km);  // another seed, other orbits
  EXPECT_NE(SampleOrbit(f, 7, 0).a_km, SampleOrbit(f, 7, 1).a_km);
}

TEST(Family, AMemberIsTheBaseOnAnotherOrbitAndItsResolvedTextIsTheSameScenario) {
  const Family f = Parse(kLeoFamily, SsoText());
  const astro::OrbitalElements c = SampleOrbit(f, 1, 3);
  const Scenario m = MemberScenario(f, c, "leo_family-train-003");
  EXPECT_EQ(m.name, "leo_family-train-003");
  EXPECT_EQ(m.chief.a_km, c.a_km);
  EXPECT_EQ(m.chief.nu_rad, c.nu_rad);
  EXPECT_EQ(m.loop_hash, f.base.loop_hash);  // same loop, another orbit
  EXPECT_NE(m.hash, f.base.hash);
  EXPECT_EQ(m.start_form, "vnb");
  EXPECT_TRUE(WhyOutside(f.orbits, m).empty()) << WhyOutside(f.orbits, m);
  // What ltsg learn writes to <out>.learn/orbits/: the same scenario when read back.
  const Scenario back = ParseScenario(m.resolved_toml, "orbit.toml");
  EXPECT_EQ(back.hash, m.hash);
  EXPECT_EQ(back.loop_hash, m.loop_hash);
}

TEST(Family, ASCenarioOutsideSaysWhichElementOrWhatElseDiffers) {
  const Family f = Parse(kLeoFamily, SsoText());
  const Scenario low = ParseScenario(SsoText(), "low.toml", {"chief.a_km=6600.0", "chief.e=0.0"});
  EXPECT_NE(WhyOutside(f.orbits, low).find("perigee altitude 221.863 km is outside"),
            std::string::npos)
      << WhyOutside(f.orbits, low);
  const Scenario ecc = ParseScenario(SsoText(), "ecc.toml", {"chief.e=0.01"});
  EXPECT_NE(WhyOutside(f.orbits, ecc).find("eccentricity"), std::string::npos);
  // Another cone: the loop differs, whatever the orbit.
  const Scenario cone =
      ParseScenario(SsoText(), "cone.toml", {"constraints.cone_half_angle_deg=25.0"});
  EXPECT_NE(WhyOutside(f.orbits, cone).find("loop hash"), std::string::npos);
  // The mission, the start, the dispersion and the learning keys do not change the loop.
  const Scenario same = ParseScenario(
      SsoText(), "same.toml",
      {"mission.duration_periods=3.0", "deputy.dr_vnb_km=[-20.0, 0.0, 0.0]",
       "dispersion.position_sigma_frac=0.2", "learning.hybrid_n1=5", "scenario.name=\"x\""});
  EXPECT_TRUE(WhyOutside(f.orbits, same).empty()) << WhyOutside(f.orbits, same);
  // Angle ranges wrap: [350, 370] deg holds 5 deg.
  const Family wrap = Parse(kLeoFamily + "nu0_deg = [350.0, 370.0]\n", SsoText());
  EXPECT_TRUE(WhyOutside(wrap.orbits, ParseScenario(SsoText(), "a.toml",
                                                    {"chief.nu0_rad=" + std::to_string(5 * kDeg)}))
                  .empty());
  EXPECT_NE(WhyOutside(wrap.orbits, ParseScenario(SsoText(), "b.toml",
                                                  {"chief.nu0_rad=" + std::to_string(20 * kDeg)}))
                .find("true anomaly"),
            std::string::npos);
}

TEST(Family, BadFamilyFilesNameTheKey) {
  const std::string base = SsoText();
  Refusal([&] { Parse("[family]\nname = \"x\"\nscenario = \"s\"\n", base); },
          "family.perigee_altitude_km");
  Refusal([&] { Parse(kLeoFamily + "altitude_km = [1.0, 2.0]\n", base); }, "family.altitude_km");
  Refusal([&] { Parse(kLeoFamily + "[chief]\na_km = 7000.0\n", base); }, "chief");
  Refusal(
      [&] {
        Parse(
            "[family]\nname = \"x\"\nscenario = \"s\"\nperigee_altitude_km = [900.0, 300.0]\n"
            "eccentricity = [0.0, 0.1]\n",
            base);
      },
      "family.perigee_altitude_km");
  Refusal(
      [&] {
        Parse(
            "[family]\nname = \"x\"\nscenario = \"s\"\nperigee_altitude_km = [300.0, 900.0]\n"
            "eccentricity = [0.0, 1.0]\n",
            base);
      },
      "family.eccentricity");
  Refusal([&] { Parse(kLeoFamily + "raan_deg = [0.0, 400.0]\n", base); }, "family.raan_deg");
  Refusal(
      [&] {
        Parse(
            "[family]\nname = \"x\"\nscenario = \"s\"\nperigee_altitude_km = [300.0, 900.0]\n"
            "eccentricity = [0.0, 0.1]\ninclination_deg = [0.0, 190.0]\n",
            base);
      },
      "family.inclination_deg");
  // A base whose start is in ECI would put the Deputy elsewhere on every other orbit.
  const std::string why =
      Refusal([&] { Parse(kLeoFamily, Read(testing::SourcePath("scenarios/molniya.toml"))); },
              "family.scenario");
  EXPECT_NE(why.find("relative to the Chief"), std::string::npos) << why;
  // A perigee inside the Earth makes members that are no scenario.
  Refusal(
      [&] {
        Parse(
            "[family]\nname = \"x\"\nscenario = \"s\"\nperigee_altitude_km = [-100.0, 900.0]\n"
            "eccentricity = [0.0, 0.1]\n",
            base);
      },
      "family.perigee_altitude_km");
}

TEST(Family, LoadFamilyNamesAMissingBaseScenario) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ltsg_family_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "f.toml").string();
  std::ofstream(path) << "[family]\nname = \"x\"\nscenario = \"nowhere.toml\"\n"
                         "perigee_altitude_km = [300.0, 900.0]\neccentricity = [0.0, 0.1]\n";
  const std::string why = Refusal([&] { io::LoadFamily(path); }, "family.scenario");
  EXPECT_NE(why.find("nowhere.toml"), std::string::npos) << why;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ltsg::config
