// SPDX-License-Identifier: MIT
// `ltsg export-governor`: a scenario's governor as one governor file (flight/governor_file.hpp,
// docs/flight.md), with its tables optionally in single precision or at a coarser node spacing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ltsg/astro/ephemeris.hpp"
#include "ltsg/config/scenario.hpp"
#include "ltsg/flight/governor_file.hpp"

namespace ltsg::run {

struct ExportGovernorOptions {
  std::string governor = "tsg";  ///< "tsg" or "ltsg"
  std::string models_dir;        ///< ltsg: "" = the scenario's default (DefaultModelDir)
  astro::TablePrecision ephemeris_precision = astro::TablePrecision::kDouble;
  astro::TablePrecision gains_precision = astro::TablePrecision::kDouble;
  /// Largest node spacing of the tables, s; 0 = the scenario's controller.table_step_s.
  double table_step_s = 0.0;
  /// ltsg: the portable LSTM kernel on every target (flight/governor_file.hpp).
  bool portable_inference = false;
};

struct ExportedGovernor {
  std::vector<std::uint8_t> bytes;              ///< the file
  std::vector<flight::FootprintRow> footprint;  ///< per table, from loading the bytes back
  double build_time_s = 0.0;                    ///< tables, certificate and encoding
};

/// Builds the governor the scenario flies (its [faults] tightening included) on tables of the
/// asked precision and spacing, its certificate on those very tables, and the file; loads the
/// file back to check it. Throws InputError naming the option or the model directory.
ExportedGovernor ExportGovernor(const config::Scenario& scenario,
                                const ExportGovernorOptions& options);

/// The governor model of ExportGovernor without the file: the scenario's model on tables of the
/// asked precision and spacing (what a flight governor loaded from such a file flies).
governor::ClosedLoopModel ExportedModelOf(const config::Scenario& scenario,
                                          const ExportGovernorOptions& options);

}  // namespace ltsg::run
