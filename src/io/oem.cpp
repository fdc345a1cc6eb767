// SPDX-License-Identifier: MIT
#include "ltsg/io/oem.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <ctime>

#include "ltsg/common/errors.hpp"

namespace ltsg::io {
namespace {

struct OemObject {
  const char* name;
  const char* id_suffix;
  int first;  ///< first of its six columns in a trajectory row
  const char* interpolation;
  int degree;
  const char* comment;
};

// Chief and target are Keplerian (smooth): Lagrange of degree 7. The Deputy's thrust is held
// over each control step and changes at the samples: Hermite of degree 3 on its velocities.
constexpr OemObject kObjects[] = {
    {"CHIEF", "chief", 1, "LAGRANGE", 7, "the Chief: a two-body Keplerian orbit"},
    {"DEPUTY", "deputy", 7, "HERMITE", 3,
     "the Deputy as flown; thrust held over each control step, changed at the samples"},
    {"VIRTUAL TARGET", "virtual-target", 13, "LAGRANGE", 7,
     "the governor's virtual target X_c(t + t_back): a point, not a spacecraft"},
};

std::string CreationDate() {
  std::time_t now = std::time(nullptr);
  if (const char* sde = std::getenv("SOURCE_DATE_EPOCH"); sde != nullptr && *sde != '\0')
    now = static_cast<std::time_t>(std::strtoll(sde, nullptr, 10));
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  return fmt::format("{:04d}-{:02d}-{:02d}T{:02d}:{:02d}:{:02d}", tm.tm_year + 1900, tm.tm_mon + 1,
                     tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec);
}

bool Defined(const record::TrajectoryTable& table, int first) {
  for (std::size_t i = 0; i < table.rows(); ++i)
    for (int c = 0; c < 6; ++c)
      if (!std::isfinite(table.row(i)[first + c])) return false;
  return table.rows() > 0;
}

}  // namespace

std::string OemText(const config::Scenario& sc,
                    const std::string& governor,
                    const record::TrajectoryTable& table) {
  if (!sc.epoch_value)
    throw InputError(sc.source, "scenario.epoch",
                     "an OEM file needs the calendar time of t = 0: set scenario.epoch, e.g. "
                     "--set 'scenario.epoch=\"2026-12-22T09:00:00 UTC\"'");
  const astro::Epoch& epoch = *sc.epoch_value;
  const auto tag = [&](double t_s) { return astro::CalendarAfter(epoch, t_s, 6); };
  std::string out = "CCSDS_OEM_VERS = 2.0\n";
  out += fmt::format("COMMENT ltsg scenario {} (hash {}), governor {}\n", sc.name,
                     sc.hash.substr(0, 16), governor);
  out += "COMMENT two-body motion about the Earth; inertial axes of the scenario's elements\n";
  out += "CREATION_DATE = " + CreationDate() + "\n";
  out += "ORIGINATOR = LTSG\n";
  for (const OemObject& o : kObjects) {
    if (!Defined(table, o.first)) continue;
    out += "\nMETA_START\n";
    out += fmt::format("OBJECT_NAME = {}\n", o.name);
    out += fmt::format("OBJECT_ID = {}-{}\n", sc.name, o.id_suffix);
    out += "CENTER_NAME = EARTH\n";
    out += "REF_FRAME = EME2000\n";
    out += fmt::format("TIME_SYSTEM = {}\n", astro::ToString(epoch.scale));
    out += "START_TIME = " + tag(table.row(0)[0]) + "\n";
    out += "STOP_TIME = " + tag(table.row(table.rows() - 1)[0]) + "\n";
    out +=
        fmt::format("INTERPOLATION = {}\nINTERPOLATION_DEGREE = {}\n", o.interpolation, o.degree);
    out += "META_STOP\n\n";
    out += fmt::format("COMMENT {}; km and km/s\n", o.comment);
    for (std::size_t i = 0; i < table.rows(); ++i) {
      const double* r = table.row(i);
      // Shortest decimal text that reads back to the same double.
      out += fmt::format("{} {} {} {} {} {} {}\n", tag(r[0]), r[o.first], r[o.first + 1],
                         r[o.first + 2], r[o.first + 3], r[o.first + 4], r[o.first + 5]);
    }
  }
  return out;
}

}  // namespace ltsg::io
