// SPDX-License-Identifier: MIT
// Plot data of `ltsg report`: trajectory CSVs of a campaign (--retain full) or of a simulate
// comparison reduced to the plotted quantities (VNB relative position, distances and speeds to
// the Chief and to the virtual target, |u|, t_back, h1..h3), decimated to a bounded row count.
#pragma once

#include <string>
#include <vector>

namespace ltsg::io {

struct ReportInput {
  std::string governor;
  std::vector<std::string> trajectory_csv;  ///< one per run
  std::vector<long> run_index;
};

/// Reads the trajectory CSVs of each governor and writes `<out_dir>/<governor>.csv` with columns
/// run,t_s,v_km,n_km,b_km,dist_chief_km,speed_chief_km_s,dist_target_km,speed_target_km_s,
/// u_km_s2,t_back_s,h1,h2_km_s2,h3_km_s keeping every k-th row so that each run has at most
/// `max_rows` rows (the last row always kept). Throws InputError naming a malformed file.
void WriteReportData(const std::vector<ReportInput>& inputs,
                     const std::string& out_dir,
                     int max_rows);

}  // namespace ltsg::io
