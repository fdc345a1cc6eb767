// SPDX-License-Identifier: MIT
// Plot data of `ltsg report`: the trajectories of a campaign (--retain full) or of a simulate
// comparison, from results.h5 or trajectory CSVs, reduced to the plotted quantities (VNB
// relative position, distances and speeds to the Chief and to the virtual target, |u|, t_back,
// h1..h3) on a bounded number of rows that still resolves the last metres.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ltsg/io/results_file.hpp"

namespace ltsg::io {

struct ReportRun {
  long run_index = 0;
  std::string status;                     ///< the record's ("success", "not_docked", ...)
  std::function<TrajectoryTable()> load;  ///< read when its turn comes (memory: one run)
};

struct ReportInput {
  std::string governor;
  std::vector<ReportRun> runs;
};

/// Reads a trajectory.csv. Throws InputError naming the file and line on a malformed row.
TrajectoryTable ReadTrajectoryCsv(const std::string& path);

/// Writes `<out_dir>/<governor>.csv` with columns run,t_s,v_km,n_km,b_km,dist_chief_km,
/// speed_chief_km_s,dist_target_km,speed_target_km_s,u_km_s2,t_back_s,h1,h2_km_s2,h3_km_s.
/// Rows kept: every k-th (so that a run has about `max_rows`), every row that brings the Deputy
/// 3 % closer to the Chief than the last kept one (log-spaced in distance down to docking),
/// and the last.
void WriteReportData(const std::vector<ReportInput>& inputs,
                     const std::string& out_dir,
                     int max_rows);

}  // namespace ltsg::io
