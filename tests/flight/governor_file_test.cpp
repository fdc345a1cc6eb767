// SPDX-License-Identifier: MIT
// The governor file (docs/flight.md): what it holds flies as the scenario's governor does, a
// damaged file is refused with the part named, and the C interface reports instead of throwing.
#include "ltsg/flight/governor_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "ltsg/governor_c.h"
#include "ltsg/io/config_files.hpp"
#include "ltsg/run/export_governor.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/sim/dispersion.hpp"
#include "testing/fixtures.hpp"

namespace ltsg {
namespace {

config::Scenario Leo() { return io::LoadScenario(testing::SourcePath("scenarios/leo.toml"), {}); }

std::vector<std::uint8_t> LeoFile(const run::ExportGovernorOptions& o = {}) {
  return run::ExportGovernor(Leo(), o).bytes;
}

void PutU32(std::vector<std::uint8_t>* b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i)
    (*b)[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}
void PutU64(std::vector<std::uint8_t>* b, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i)
    (*b)[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}
// Rewrites the header's size and CRC after an edit of the body.
void Reseal(std::vector<std::uint8_t>* b) {
  PutU64(b, 16, b->size());
  PutU32(b, 24, flight::Crc32(b->data() + 32, b->size() - 32));
}

std::string LoadError(const std::vector<std::uint8_t>& b) {
  std::string why;
  const auto g = flight::FlightGovernor::Load(b.data(), b.size(), &why);
  return g ? std::string() : why;
}

TEST(GovernorFile, Crc32IsZlibs) {
  const char* text = "123456789";
  EXPECT_EQ(flight::Crc32(reinterpret_cast<const std::uint8_t*>(text), 9), 0xCBF43926u);
}

TEST(GovernorFile, TheLoadedModelIsTheScenariosBitForBit) {
  const config::Scenario sc = Leo();
  const run::ScenarioModel reference(sc);
  const std::vector<std::uint8_t> bytes = LeoFile();
  std::string why;
  const auto g = flight::FlightGovernor::Load(bytes.data(), bytes.size(), &why);
  ASSERT_TRUE(g) << why;
  const governor::ClosedLoopModel& a = reference.model();
  const governor::ClosedLoopModel& b = g->model();
  EXPECT_EQ(a.horizon_steps(), b.horizon_steps());
  EXPECT_EQ(a.ephemeris().NodeValues(), b.ephemeris().NodeValues());
  EXPECT_EQ(a.gains().NodeValues(), b.gains().NodeValues());
  const State x = sim::NominalStart(a, 0, sc.deputy_mean);
  for (const long k : {0L, 1L, 777L, 5579L, 123456L})
    for (const double s : {0.0, -0.37, -12.5, -2000.0}) {
      EXPECT_EQ(a.ChiefAt(k), b.ChiefAt(k));
      EXPECT_EQ(a.Control(k, x, s), b.Control(k, x, s));
    }
  ASSERT_NE(g->certificate(), nullptr);
  for (const double s : {0.0, -1e-5, -0.01, -3.0, -99.0, -150.0})
    EXPECT_EQ(g->certificate()->Radius(s), reference.certificate()->Radius(s)) << s;
  EXPECT_EQ(g->certificate()->S(), reference.certificate()->S());
  EXPECT_EQ(g->mission().update_every_steps, 10);
  EXPECT_EQ(g->mission().deputy0, x);
  EXPECT_EQ(g->scenario_hash(), sc.hash);
}

TEST(GovernorFile, SinglePrecisionHalvesTheTablesAndRoundsEveryNode) {
  run::ExportGovernorOptions o;
  o.ephemeris_precision = astro::TablePrecision::kSingle;
  o.gains_precision = astro::TablePrecision::kSingle;
  const std::vector<std::uint8_t> single = LeoFile(o), full = LeoFile();
  EXPECT_LT(single.size() * 100, full.size() * 52);
  std::string why;
  const auto a = flight::FlightGovernor::Load(full.data(), full.size(), &why);
  const auto b = flight::FlightGovernor::Load(single.data(), single.size(), &why);
  ASSERT_TRUE(a && b) << why;
  EXPECT_EQ(b->model().ephemeris().table_bytes() * 2, a->model().ephemeris().table_bytes());
  EXPECT_EQ(b->model().gains().table_bytes() * 2, a->model().gains().table_bytes());
  // float32 keeps 24 bits: about 4e-4 km at 6800 km, 1e-7 relative on a gain.
  double worst_km = 0.0;
  for (long k = 0; k < 5580; k += 7)
    worst_km = std::max(worst_km,
                        (Position(a->model().ChiefAt(k)) - Position(b->model().ChiefAt(k))).norm());
  EXPECT_GT(worst_km, 0.0);
  EXPECT_LT(worst_km, 1e-3);
}

TEST(GovernorFile, EveryDamageIsRefusedNamingThePart) {
  const std::vector<std::uint8_t> good = LeoFile();
  ASSERT_EQ(LoadError(good), "");
  std::vector<std::uint8_t> b = good;
  b.pop_back();
  EXPECT_NE(LoadError(b).find("truncated"), std::string::npos) << LoadError(b);
  b = good;
  b[0] = 'X';
  EXPECT_NE(LoadError(b).find("not a governor file"), std::string::npos);
  b = good;
  b[1000] ^= 0x40;
  EXPECT_EQ(LoadError(b).rfind("checksum", 0), 0u) << LoadError(b);
  b = good;
  PutU32(&b, 8, flight::kGovernorFileVersion + 1);
  EXPECT_NE(LoadError(b).find("newer ltsg"), std::string::npos) << LoadError(b);
  b = std::vector<std::uint8_t>(good.begin(), good.begin() + 20);
  EXPECT_NE(LoadError(b).find("at least 32"), std::string::npos);
  // A section this version does not know is skipped; a known one cut short is refused.
  b = good;
  const std::uint8_t extra[] = {'N', 'E', 'W', 'S', 0, 0, 0, 0, 3, 0, 0, 0, 0, 0, 0, 0, 1, 2, 3};
  b.insert(b.end(), extra, extra + sizeof extra);
  PutU32(&b, 28, 1 + static_cast<std::uint32_t>(good[28] | good[29] << 8));
  Reseal(&b);
  EXPECT_EQ(LoadError(b), "");
  b = good;
  PutU64(&b, 32 + 8, 5);  // META claims 5 bytes
  Reseal(&b);
  EXPECT_NE(LoadError(b).find("section META"), std::string::npos) << LoadError(b);
}

TEST(GovernorFile, TheCInterfaceReportsAndNeverThrows) {
  ltsg_governor* g = nullptr;
  char message[256];
  EXPECT_EQ(ltsg_governor_create("/nonexistent/gov.bin", &g, message, sizeof message),
            LTSG_ERROR_IO);
  EXPECT_EQ(g, nullptr);
  EXPECT_NE(std::string(message).find("/nonexistent/gov.bin: cannot open"), std::string::npos);
  std::vector<std::uint8_t> bytes = LeoFile();
  bytes[500] ^= 1;
  EXPECT_EQ(ltsg_governor_create_from_memory(bytes.data(), bytes.size(), &g, message, 16),
            LTSG_ERROR_CHECKSUM);
  EXPECT_EQ(std::strlen(message), 15u);  // truncated to the buffer
  bytes[500] ^= 1;
  ASSERT_EQ(
      ltsg_governor_create_from_memory(bytes.data(), bytes.size(), &g, message, sizeof message),
      LTSG_OK)
      << message;
  ltsg_info info;
  ASSERT_EQ(ltsg_governor_info(g, &info), LTSG_OK);
  EXPECT_EQ(info.kind, 0);
  EXPECT_EQ(info.shift_sign, -1.0);
  ltsg_update u;
  EXPECT_EQ(ltsg_governor_update(g, 10, info.deputy0, &u), LTSG_ERROR_STATE);
  EXPECT_EQ(ltsg_governor_update(g, 10, nullptr, &u), LTSG_ERROR_ARGUMENT);
  ltsg_initial init;
  ASSERT_EQ(ltsg_governor_initialize(g, 0, info.deputy0, &init), LTSG_OK);
  ASSERT_TRUE(init.feasible);
  EXPECT_EQ(ltsg_governor_shift(g), init.t_back_s);
  double nan_state[6];
  std::memcpy(nan_state, info.deputy0, sizeof nan_state);
  nan_state[2] = std::numeric_limits<double>::quiet_NaN();
  ASSERT_EQ(ltsg_governor_update(g, 10, nan_state, &u), LTSG_OK);
  EXPECT_TRUE(u.flags & LTSG_FLAG_UNVERIFIED);
  EXPECT_EQ(u.t_back_s, init.t_back_s);  // the shift in force is kept
  double u_km_s2[3], chief[6], next[6];
  EXPECT_EQ(ltsg_governor_control(g, 0, info.deputy0, u_km_s2, nullptr), LTSG_OK);
  EXPECT_EQ(ltsg_governor_chief(g, -1, chief), LTSG_ERROR_ARGUMENT);
  EXPECT_EQ(ltsg_governor_propagate(g, info.deputy0, u_km_s2, next), LTSG_OK);
  ltsg_governor_destroy(g);
  ltsg_governor_destroy(nullptr);
  EXPECT_STREQ(ltsg_status_string(LTSG_ERROR_CHECKSUM), "checksum mismatch");
}

}  // namespace
}  // namespace ltsg
