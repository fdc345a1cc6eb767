// SPDX-License-Identifier: MIT
#include "ltsg/astro/epoch.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace ltsg::astro {
namespace {

TEST(Epoch, ParsesBothScalesAndPrintsTheCalendar) {
  const Epoch e = ParseEpoch("2026-12-22T09:30:15.25 UTC");
  EXPECT_EQ(e.scale, TimeScale::kUtc);
  EXPECT_EQ(e.mjd, 61396);  // MJD of 2026-12-22 (JD 2461396.5)
  EXPECT_DOUBLE_EQ(e.second_of_day, 9 * 3600 + 30 * 60 + 15.25);
  EXPECT_EQ(CalendarAfter(e, 0.0, 3), "2026-12-22T09:30:15.250");
  EXPECT_EQ(CalendarAfter(ParseEpoch("2000-01-01T12:00:00Z"), 0.0, 0), "2000-01-01T12:00:00");
  EXPECT_EQ(ParseEpoch("2000-01-01T12:00:00 TDB").scale, TimeScale::kTdb);
  // Across a month, a year and a leap day.
  EXPECT_EQ(CalendarAfter(ParseEpoch("2024-02-28T23:00:00 TDB"), 7200.0, 0), "2024-02-29T01:00:00");
  EXPECT_EQ(CalendarAfter(ParseEpoch("2025-12-31T23:59:59.5 TDB"), 1.0, 1),
            "2026-01-01T00:00:00.5");
  EXPECT_EQ(CalendarAfter(ParseEpoch("2026-03-01T00:00:00 TDB"), -1.0, 0), "2026-02-28T23:59:59");
}

// The last leap second so far: 2016-12-31T23:59:60 UTC. SI seconds run through it; TDB has none.
TEST(Epoch, UtcCountsTheLeapSecond) {
  const Epoch e = ParseEpoch("2016-12-31T23:59:50 UTC");
  EXPECT_EQ(CalendarAfter(e, 10.0, 0), "2016-12-31T23:59:60");
  EXPECT_EQ(CalendarAfter(e, 10.5, 1), "2016-12-31T23:59:60.5");
  EXPECT_EQ(CalendarAfter(e, 11.0, 0), "2017-01-01T00:00:00");
  EXPECT_EQ(CalendarAfter(e, 15.0, 0), "2017-01-01T00:00:04");
  EXPECT_EQ(CalendarAfter(ParseEpoch("2017-01-01T00:00:04 UTC"), -15.0, 0), "2016-12-31T23:59:50");
  EXPECT_EQ(CalendarAfter(ParseEpoch("2016-12-31T23:59:50 TDB"), 15.0, 0), "2017-01-01T00:00:05");
  EXPECT_EQ(CalendarAfter(ParseEpoch("2016-12-31T23:59:60.2 UTC"), 1.0, 1),
            "2017-01-01T00:00:00.2");
  EXPECT_EQ(TaiMinusUtc(57753), 36);  // 2016-12-31
  EXPECT_EQ(TaiMinusUtc(57754), 37);
  EXPECT_EQ(TaiMinusUtc(61396), 37);
}

TEST(Epoch, RoundingCarriesIntoTheNextDay) {
  EXPECT_EQ(CalendarAfter(ParseEpoch("2026-06-30T23:59:59.9999999 UTC"), 0.0, 3),
            "2026-07-01T00:00:00.000");
}

TEST(Epoch, MalformedEpochsSayWhy) {
  const auto why = [](const char* text) {
    try {
      ParseEpoch(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(why("2026-12-22T09:00:00").find("no time scale"), std::string::npos);
  EXPECT_NE(why("2026-12-22 09:00:00 UTC").find("expected YYYY-MM-DD"), std::string::npos);
  EXPECT_NE(why("2026-02-29T00:00:00 UTC").find("no such day"), std::string::npos);
  EXPECT_NE(why("2026-13-01T00:00:00 UTC").find("month"), std::string::npos);
  EXPECT_NE(why("2026-12-22T24:00:00 UTC").find("hour"), std::string::npos);
  EXPECT_NE(why("2026-12-31T23:59:60 UTC").find("no leap second"), std::string::npos);
  EXPECT_NE(why("1970-01-01T00:00:00 UTC").find("from 1972"), std::string::npos);
  EXPECT_NE(why("2026-12-22T09:00:00. UTC").find("expected"), std::string::npos);
  EXPECT_NE(why("2026-12-22T09:00:0x UTC").find("expected"), std::string::npos);
  EXPECT_EQ(why("2016-12-31T23:59:60.5 UTC"), "accepted");
}

}  // namespace
}  // namespace ltsg::astro
