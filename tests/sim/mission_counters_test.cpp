// SPDX-License-Identifier: MIT
#include "ltsg/sim/mission_counters.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "ltsg/io/campaign_files.hpp"
#include "ltsg/run/campaign.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::sim {
namespace {

TEST(MissionCounters, TheTableNamesEveryMemberOnce) {
  std::set<std::string> names;
  MissionCounters c;
  long next = 1;
  for (const CounterField& f : CounterFields()) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name << " twice";
    EXPECT_EQ(c.*f.member, 0) << f.name << ": same member as another row";
    c.*f.member = next++;
  }
  // A member without a row would be neither written nor read: the table covers the struct.
  EXPECT_EQ(sizeof(MissionCounters), CounterFields().size() * sizeof(long));
}

TEST(MissionCounters, AddSumsAndKeepsTheLargestMaximum) {
  MissionCounters a, b;
  a.violations = 2;
  b.violations = 3;
  a.update_steps_max = 70;
  b.update_steps_max = 50;
  a += b;
  EXPECT_EQ(a.violations, 5);
  EXPECT_EQ(a.update_steps_max, 70);
}

TEST(MissionCounters, RecordsWriteAndReadEveryCounter) {
  record::RunRecord r;
  r.governor = "tsg";
  r.status = sim::MissionStatus::kSuccess;
  long next = 1;
  for (const CounterField& f : CounterFields()) r.*f.member = next++;
  const record::RunRecord back = io::ParseRunRecord(io::RunRecordFileText(r), "test.json");
  EXPECT_EQ(static_cast<const MissionCounters&>(back), static_cast<const MissionCounters&>(r));
}

// LEO, seed 7, run 15: the TSG backs off once the kept shift's extension finds a violation
// about one period ahead (docs/performance.md): counted as a recovered update.
TEST(MissionCounters, RecoveredUpdatesAreTheUpdatesThatBackedOff) {
  const auto& sc = testing::ShippedScenario("leo");
  const record::RunRecord r = run::FlyCase(
      sc, testing::ShippedModel("leo"), &testing::ShippedCertificate("leo"), "tsg", 7, 15, nullptr);
  EXPECT_GT(r.recovered_updates, 0);
  EXPECT_LT(r.recovered_updates, r.active_updates);
  EXPECT_EQ(r.violations, 0);
}

}  // namespace
}  // namespace ltsg::sim
