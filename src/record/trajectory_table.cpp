// SPDX-License-Identifier: MIT
#include "ltsg/record/trajectory_table.hpp"

#include <bit>
#include <cmath>
#include <limits>

#include "ltsg/astro/frames.hpp"
#include "ltsg/digest/sha256.hpp"

namespace ltsg::record {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the trajectory hash hashes the in-memory doubles as little-endian bytes");
static_assert(std::numeric_limits<double>::is_iec559);

// Fills the 26 values of one row (kTrajectoryColumns, trajectory.csv's order).
void FillRow(const sim::TrajectorySample& s, double* out) {
  int c = 0;
  out[c++] = Canonical(s.t_s);
  for (const State* x : {&s.chief, &s.deputy, &s.virtual_target})
    for (int i = 0; i < 6; ++i) out[c++] = Canonical((*x)[i]);
  for (int i = 0; i < 3; ++i) out[c++] = Canonical(s.u_km_s2[i]);
  out[c++] = Canonical(s.t_back_s);
  out[c++] = Canonical(s.h.h1);
  out[c++] = Canonical(s.h.h2);
  out[c++] = Canonical(s.h.h3);
}

constexpr char kVnbFrame[] =
    "Chief's rotating VNB: x along the Chief's velocity, y along the orbit normal r x v, "
    "z = x cross y (paper Sec. II.A)";

const std::vector<TrajectoryColumn>& TheColumns() {
  static const std::vector<TrajectoryColumn> c = {
      {"t_s", 1, 0, "s", "none", "time since the start of the mission"},
      {"chief_eci", 6, 1, "km, km/s", "ECI", "Chief state [x y z vx vy vz]"},
      {"deputy_eci", 6, 7, "km, km/s", "ECI", "Deputy state [x y z vx vy vz]"},
      {"target_eci", 6, 13, "km, km/s", "ECI", "virtual target X_c(t + t_back)"},
      {"u_km_s2", 3, 19, "km/s^2", "ECI", "commanded acceleration (saturated)"},
      {"t_back_s", 1, 22, "s", "none", "time shift flown"},
      {"h1", 1, 23, "1", "none", "line-of-sight cone constraint value (<= 0 satisfied)"},
      {"h2_km_s2", 1, 24, "km/s^2", "none", "thrust constraint value (<= 0 satisfied)"},
      {"h3_km_s", 1, 25, "km/s", "none", "soft-docking constraint value (<= 0 satisfied)"},
      {"rel_position_vnb_km", 3, -1, "km", kVnbFrame, "Deputy minus Chief, position"},
      {"rel_velocity_vnb_km_s", 3, -2, "km/s", kVnbFrame,
       "Deputy minus Chief, velocity as seen in the rotating frame"},
  };
  return c;
}

}  // namespace

double Canonical(double v) { return std::isnan(v) ? std::numeric_limits<double>::quiet_NaN() : v; }

State RelativeVnbOfRow(const double* row, double mu_km3_s2) {
  return astro::ToRotatingVnb(State(row + 1), State(row + 7), mu_km3_s2);  // Chief, Deputy
}

State RelativeLvlhOfRow(const double* row) {
  return astro::ToRotatingLvlh(State(row + 1), State(row + 7));
}

std::span<const TrajectoryColumn> TrajectoryColumns() { return TheColumns(); }

std::vector<std::string> CsvColumnNames() {
  std::vector<std::string> names;
  for (const TrajectoryColumn& c : TheColumns()) {
    if (c.first < 0) continue;
    const std::string name = c.name;
    if (c.width == 1) {
      names.push_back(name);
    } else if (c.width == 6) {  // "<object>_eci": position km, velocity km/s
      const std::string object = name.substr(0, name.rfind('_'));
      for (const char* s : {"x_km", "y_km", "z_km", "vx_km_s", "vy_km_s", "vz_km_s"})
        names.push_back(object + "_" + s);
    } else {  // "u_km_s2": one column per axis
      const std::size_t unit = name.find('_');
      for (const char* a : {"x", "y", "z"})
        names.push_back(name.substr(0, unit) + a + name.substr(unit));
    }
  }
  return names;
}

// ---- tables and hashes ----

TrajectoryTable TableOf(const std::vector<sim::TrajectorySample>& trajectory) {
  TrajectoryTable t;
  t.values.resize(trajectory.size() * kTrajectoryColumns);
  for (std::size_t i = 0; i < trajectory.size(); ++i)
    FillRow(trajectory[i], t.values.data() + i * kTrajectoryColumns);
  return t;
}

std::string TrajectorySha256(const TrajectoryTable& table) {
  digest::Sha256 h;
  h.Update(table.values.data(), table.values.size() * sizeof(double));
  return h.HexDigest();
}

std::string TrajectorySha256(const std::vector<sim::TrajectorySample>& trajectory) {
  // Rows are gathered into a 64 KB block before hashing: one OpenSSL call per block.
  constexpr std::size_t kRowsPerBlock = 315;
  std::vector<double> block(kRowsPerBlock * kTrajectoryColumns);
  digest::Sha256 h;
  std::size_t n = 0;
  for (const sim::TrajectorySample& s : trajectory) {
    FillRow(s, block.data() + n * kTrajectoryColumns);
    if (++n == kRowsPerBlock) {
      h.Update(block.data(), n * kTrajectoryColumns * sizeof(double));
      n = 0;
    }
  }
  h.Update(block.data(), n * kTrajectoryColumns * sizeof(double));
  return h.HexDigest();
}

}  // namespace ltsg::record
