// SPDX-License-Identifier: MIT
// An absolute epoch for the mission's clock (docs/units_and_frames.md, "Time"): a calendar
// date-time in UTC or TDB, and the calendar time a given number of SI seconds later, counting
// UTC's leap seconds.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace ltsg::astro {

enum class TimeScale { kUtc, kTdb };
const char* ToString(TimeScale scale);

/// A calendar instant: the day as a Modified Julian Date and the seconds into it.
struct Epoch {
  TimeScale scale = TimeScale::kUtc;
  std::int64_t mjd = 0;
  double second_of_day = 0.0;  ///< [0, 86400); [86400, 86401) inside a UTC leap second, s
};

/// Parses "YYYY-MM-DDThh:mm:ss[.fff] UTC" or "... TDB" ("Z" in place of " UTC" is UTC).
/// UTC starts in 1972 (integer leap seconds); years 1900 to 2200 otherwise. Throws
/// std::invalid_argument with the reason.
Epoch ParseEpoch(std::string_view text);

/// The instant `elapsed_s` SI seconds after `epoch`, as "YYYY-MM-DDThh:mm:ss.fff" in the
/// epoch's scale with `decimals` (0 to 9) digits of the second. UTC counts the leap seconds of
/// the IERS table (the last one at the end of 2016; none since), so a reading can be 23:59:60.
std::string CalendarAfter(const Epoch& epoch, double elapsed_s, int decimals = 6);

/// TAI - UTC on a UTC day (MJD), s: 10 on 1972-01-01, 37 since 2017-01-01.
int TaiMinusUtc(std::int64_t mjd);

}  // namespace ltsg::astro
