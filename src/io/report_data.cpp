// SPDX-License-Identifier: MIT
#include "ltsg/io/report_data.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "ltsg/astro/frames.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"
#include "ltsg/io/results.hpp"

namespace ltsg::io {
namespace {

bool ParseRow(const std::string& line, double* v) {
  const char* p = line.data();
  const char* end = p + line.size();
  for (int c = 0; c < kTrajectoryColumns; ++c) {
    if (end - p >= 3 && p[0] == 'n' && p[1] == 'a' && p[2] == 'n') {
      v[c] = std::nan("");
      p += 3;
    } else {
      const auto r = std::from_chars(p, end, v[c]);
      if (r.ec != std::errc()) return false;
      p = r.ptr;
    }
    if (c + 1 < kTrajectoryColumns) {
      if (p == end || *p != ',') return false;
      ++p;
    }
  }
  return p == end;
}

// Closer by this factor than the last kept row: kept (about 77 rows per decade of distance).
constexpr double kCloser = 0.97;

}  // namespace

TrajectoryTable ReadTrajectoryCsv(const std::string& path) {
  std::ifstream file(path);
  if (!file)
    throw InputError(path, "", "cannot be opened (was the campaign run with --retain full?)");
  std::string line;
  std::getline(file, line);  // header
  if (line.rfind("t_s,chief_x_km", 0) != 0)
    throw InputError(path, "header", "not a trajectory CSV");
  TrajectoryTable t;
  double v[kTrajectoryColumns];
  for (long n = 2; std::getline(file, line); ++n) {
    if (!ParseRow(line, v)) throw InputError(path, fmt::format("line {}", n), "malformed row");
    t.values.insert(t.values.end(), v, v + kTrajectoryColumns);
  }
  return t;
}

void WriteReportData(const std::vector<ReportInput>& inputs,
                     const std::string& out_dir,
                     int max_rows) {
  std::filesystem::create_directories(out_dir);
  for (const ReportInput& in : inputs) {
    fmt::memory_buffer out;
    fmt::format_to(std::back_inserter(out),
                   "run,t_s,v_km,n_km,b_km,dist_chief_km,speed_chief_km_s,dist_target_km,"
                   "speed_target_km_s,u_km_s2,t_back_s,h1,h2_km_s2,h3_km_s\n");
    for (const ReportRun& run : in.runs) {
      const TrajectoryTable table = run.load();
      const std::size_t n = table.rows();
      const std::size_t k = std::max<std::size_t>(
          1, (n + static_cast<std::size_t>(max_rows) - 1) / static_cast<std::size_t>(max_rows));
      double last_kept = INFINITY;
      for (std::size_t i = 0; i < n; ++i) {
        const double* v = table.row(i);
        State c, d, t;
        for (int j = 0; j < 6; ++j) {
          c[j] = v[1 + j];
          d[j] = v[7 + j];
          t[j] = v[13 + j];
        }
        const double dist = (Position(d) - Position(c)).norm();
        if (i % k != 0 && i + 1 != n && !(dist < kCloser * last_kept)) continue;
        last_kept = dist;
        const State rel = astro::RelativeStateVnb(c, d);
        const double u = std::sqrt(v[19] * v[19] + v[20] * v[20] + v[21] * v[21]);
        fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                       run.run_index, v[0], rel[0], rel[1], rel[2], dist,
                       (Velocity(d) - Velocity(c)).norm(), (Position(d) - Position(t)).norm(),
                       (Velocity(d) - Velocity(t)).norm(), u, v[22], v[23], v[24], v[25]);
      }
    }
    WriteFileAtomic((std::filesystem::path(out_dir) / (in.governor + ".csv")).string(),
                    std::string_view(out.data(), out.size()));
  }
}

}  // namespace ltsg::io
