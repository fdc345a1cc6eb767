// SPDX-License-Identifier: MIT
#include "ltsg/astro/epoch.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "ltsg/common/check.hpp"

namespace ltsg::astro {
namespace {

// Days from 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
std::int64_t DaysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

struct Civil {
  std::int64_t y;
  unsigned m, d;
};
Civil CivilFromDays(std::int64_t z) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp < 10 ? mp + 3 : mp - 9;
  return {static_cast<std::int64_t>(yoe) + era * 400 + (m <= 2 ? 1 : 0), m, d};
}

constexpr std::int64_t kMjdOfUnixEpoch = 40587;  // 1970-01-01
std::int64_t Mjd(std::int64_t y, unsigned m, unsigned d) {
  return DaysFromCivil(y, m, d) + kMjdOfUnixEpoch;
}

// The IERS leap seconds (Bulletin C): the UTC date from which TAI - UTC holds.
struct Leap {
  int year;
  unsigned month;
  int tai_minus_utc_s;
};
constexpr std::array<Leap, 28> kLeaps = {{
    {1972, 1, 10}, {1972, 7, 11}, {1973, 1, 12}, {1974, 1, 13}, {1975, 1, 14}, {1976, 1, 15},
    {1977, 1, 16}, {1978, 1, 17}, {1979, 1, 18}, {1980, 1, 19}, {1981, 7, 20}, {1982, 7, 21},
    {1983, 7, 22}, {1985, 7, 23}, {1988, 1, 24}, {1990, 1, 25}, {1991, 1, 26}, {1992, 7, 27},
    {1993, 7, 28}, {1994, 7, 29}, {1996, 1, 30}, {1997, 7, 31}, {1999, 1, 32}, {2006, 1, 33},
    {2009, 1, 34}, {2012, 7, 35}, {2015, 7, 36}, {2017, 1, 37},
}};

// Seconds in a day of the epoch's scale: 86401 on a UTC day that ends with a leap second.
double DayLength(TimeScale scale, std::int64_t mjd) {
  if (scale == TimeScale::kTdb) return 86400.0;
  return 86400.0 + TaiMinusUtc(mjd + 1) - TaiMinusUtc(mjd);
}

unsigned DaysInMonth(std::int64_t y, unsigned m) {
  static constexpr std::array<unsigned, 12> days = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  return m == 2 && leap ? 29 : days[m - 1];
}

[[noreturn]] void Bad(std::string_view text, const std::string& why) {
  ::ltsg::internal::ThrowInvalidArgument("epoch \"" + std::string(text) + "\": " + why);
}

int Digits(std::string_view text, std::size_t at, std::size_t n) {
  int v = 0;
  const auto [end, ec] = std::from_chars(text.data() + at, text.data() + at + n, v);
  if (ec != std::errc() || end != text.data() + at + n)
    Bad(text, "expected YYYY-MM-DDThh:mm:ss[.fff] followed by \" UTC\", \" TDB\" or \"Z\"");
  return v;
}

}  // namespace

const char* ToString(TimeScale scale) { return scale == TimeScale::kUtc ? "UTC" : "TDB"; }

int TaiMinusUtc(std::int64_t mjd) {
  int value = 10;
  for (const Leap& l : kLeaps)
    if (mjd >= Mjd(l.year, l.month, 1)) value = l.tai_minus_utc_s;
  return value;
}

Epoch ParseEpoch(std::string_view text) {
  const char* shape = "expected YYYY-MM-DDThh:mm:ss[.fff] followed by \" UTC\", \" TDB\" or \"Z\"";
  Epoch e;
  std::string_view body;
  if (text.ends_with(" UTC") || text.ends_with("Z")) {
    e.scale = TimeScale::kUtc;
    body = text.substr(0, text.size() - (text.ends_with("Z") ? 1 : 4));
  } else if (text.ends_with(" TDB")) {
    e.scale = TimeScale::kTdb;
    body = text.substr(0, text.size() - 4);
  } else {
    Bad(text, "no time scale: end it with \" UTC\" (or \"Z\") or \" TDB\"");
  }
  if (body.size() < 19 || body[4] != '-' || body[7] != '-' || body[10] != 'T' || body[13] != ':' ||
      body[16] != ':')
    Bad(text, shape);
  const int y = Digits(text, 0, 4);
  const int mo = Digits(text, 5, 2);
  const int d = Digits(text, 8, 2);
  const int h = Digits(text, 11, 2);
  const int mi = Digits(text, 14, 2);
  double sec = Digits(text, 17, 2);
  if (body.size() > 19) {
    if (body[19] != '.' || body.size() == 20) Bad(text, shape);
    double scale = 0.1;
    for (std::size_t i = 20; i < body.size(); ++i, scale /= 10) {
      if (body[i] < '0' || body[i] > '9') Bad(text, shape);
      sec += (body[i] - '0') * scale;
    }
  }
  const int lo = e.scale == TimeScale::kUtc ? 1972 : 1900;
  if (y < lo || y > 2200)
    Bad(text, e.scale == TimeScale::kUtc
                  ? "a UTC epoch is from 1972 on (before, UTC had no integer leap seconds)"
                  : "the year must be from 1900 to 2200");
  if (mo < 1 || mo > 12) Bad(text, "the month must be 01 to 12");
  if (d < 1 || static_cast<unsigned>(d) > DaysInMonth(y, static_cast<unsigned>(mo)))
    Bad(text, "no such day in that month");
  if (h > 23 || mi > 59) Bad(text, "the hour must be 00 to 23 and the minute 00 to 59");
  e.mjd = Mjd(y, static_cast<unsigned>(mo), static_cast<unsigned>(d));
  e.second_of_day = h * 3600.0 + mi * 60.0 + sec;
  const bool in_leap = h == 23 && mi == 59 && DayLength(e.scale, e.mjd) > 86400.0;
  if (sec >= (in_leap ? 61.0 : 60.0))
    Bad(text, in_leap ? "the second must be below 61"
                      : "the second must be below 60 (no leap second then)");
  return e;
}

std::string CalendarAfter(const Epoch& epoch, double elapsed_s, int decimals) {
  if (decimals < 0 || decimals > 9)
    ::ltsg::internal::ThrowInvalidArgument("decimals must be 0 to 9");
  if (!std::isfinite(elapsed_s))
    ::ltsg::internal::ThrowInvalidArgument("elapsed time must be finite");
  // Whole days and the seconds into the day, rounded to the digits printed, then carried.
  const double unit = std::pow(10.0, decimals);
  std::int64_t mjd = epoch.mjd;
  double sod = epoch.second_of_day + elapsed_s;
  std::int64_t units = std::llround(sod * unit);
  for (;;) {
    const auto day = static_cast<std::int64_t>(std::llround(DayLength(epoch.scale, mjd) * unit));
    if (units >= day) {
      units -= day;
      ++mjd;
    } else if (units < 0) {
      --mjd;
      units += static_cast<std::int64_t>(std::llround(DayLength(epoch.scale, mjd) * unit));
    } else {
      break;
    }
  }
  const auto pow10 = static_cast<std::int64_t>(unit);
  std::int64_t whole = units / pow10;
  const std::int64_t frac = units % pow10;
  const int leap = whole >= 86400 ? static_cast<int>(whole - 86399) : 0;  // 23:59:60
  if (leap > 0) whole = 86399;
  const Civil c = CivilFromDays(mjd - kMjdOfUnixEpoch);
  char text[64];
  std::snprintf(text, sizeof text, "%04lld-%02u-%02uT%02lld:%02lld:%02lld",
                static_cast<long long>(c.y), c.m, c.d, static_cast<long long>(whole / 3600),
                static_cast<long long>(whole / 60 % 60), static_cast<long long>(whole % 60 + leap));
  std::string out = text;
  if (decimals > 0) {
    std::snprintf(text, sizeof text, ".%0*lld", decimals, static_cast<long long>(frac));
    out += text;
  }
  return out;
}

}  // namespace ltsg::astro
