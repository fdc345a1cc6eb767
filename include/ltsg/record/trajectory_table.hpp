// SPDX-License-Identifier: MIT
// A mission's trajectory as a table of values (docs/results.md): the rows trajectory.csv and
// results.h5 hold, the arrays results.h5 names, and the trajectory hash that identifies it.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "ltsg/common/types.hpp"
#include "ltsg/sim/mission.hpp"

namespace ltsg::record {

/// Values per trajectory row, in trajectory.csv's column order: t_s, chief ECI (6), deputy ECI
/// (6), virtual target ECI (6), u_km_s2 (3), t_back_s, h1, h2_km_s2, h3_km_s.
inline constexpr int kTrajectoryColumns = 26;

/// A trajectory as row-major rows of kTrajectoryColumns doubles. NaN is stored as one quiet NaN
/// (0x7ff8000000000000) so that its hash does not depend on a payload.
struct TrajectoryTable {
  std::vector<double> values;
  std::size_t rows() const { return values.size() / kTrajectoryColumns; }
  const double* row(std::size_t i) const { return values.data() + i * kTrajectoryColumns; }
};

TrajectoryTable TableOf(const std::vector<sim::TrajectorySample>& trajectory);

/// One array of a trajectory as results.h5 names it (docs/results.md): `width` values of each
/// row from value `first` of a TrajectoryTable row, or derived from the row (first < 0: the
/// relative state in the Chief's rotating VNB frame, -1 position, -2 velocity). Python's
/// trajectory dicts use the same table.
struct TrajectoryColumn {
  const char* name;
  int width;  ///< columns of the array (1: a vector)
  int first;
  const char* units;
  const char* frame;
  const char* description;
};
std::span<const TrajectoryColumn> TrajectoryColumns();

/// trajectory.csv's column names, made from TrajectoryColumns() (the one table every writer and
/// reader names columns from: results.h5's arrays, the CSV, Python's dicts): a state array
/// "chief_eci" gives chief_x_km .. chief_vz_km_s, "u_km_s2" gives ux_km_s2 .. uz_km_s2, a
/// scalar keeps its name. Derived arrays (first < 0) are not in the CSV.
std::vector<std::string> CsvColumnNames();

/// SHA-256 of the table's values as IEEE-754 binary64, little-endian, row after row
/// (docs/results.md, "Trajectory hash"). Equal tables, equal hashes; nothing is formatted.
std::string TrajectorySha256(const TrajectoryTable& table);

/// The same hash streamed from the samples, without building the table.
std::string TrajectorySha256(const std::vector<sim::TrajectorySample>& trajectory);

/// The Deputy relative to the Chief in the Chief's rotating VNB frame, of one table row.
State RelativeVnbOfRow(const double* row, double mu_km3_s2);

/// The same in the Chief's rotating LVLH frame (astro::ToRotatingLvlh).
State RelativeLvlhOfRow(const double* row);

/// One quiet NaN for every NaN, the value itself otherwise: what a table stores.
double Canonical(double v);

}  // namespace ltsg::record
