// SPDX-License-Identifier: MIT
// Writing and reading the outcome fields (sim::OutcomeFields()) in JSON and CSV, shared by
// summary.json, run records and runs.csv (internal to io).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "ltsg/sim/mission_outcome.hpp"

namespace ltsg::io::internal {

/// Which outcome fields a writer takes: those of `sink`, deterministic or wall clock.
struct OutcomeSelection {
  unsigned sink;
  bool wall_clock;
  bool omit_zero_counters = false;  ///< records leave out counters of options rarely set
};

bool Selected(const sim::OutcomeField& f, const OutcomeSelection& s);

/// Adds the selected fields of `o` to `j`, in table order. Optional reals absent: null.
void PutOutcome(nlohmann::ordered_json& j, const sim::MissionOutcome& o, const OutcomeSelection& s);

/// Appends the selected fields as CSV cells, each after a comma. Absent: an empty cell.
void AppendOutcomeCsv(std::string& line, const sim::MissionOutcome& o, const OutcomeSelection& s);

/// Appends the selected fields' names as CSV header cells, each after a comma.
void AppendOutcomeCsvHeader(std::string& line, const OutcomeSelection& s);

/// True for the fields every record and results.h5 has held since their first version: missing,
/// the file is damaged. A field added since reads as its default when absent.
bool InFirstVersion(const sim::OutcomeField& f);

/// Reads the selected fields of `j` into `o`, type- and range-checked (InputError naming
/// `source` and the key). A field outside InFirstVersion() may be absent.
void GetOutcome(const nlohmann::ordered_json& j,
                const std::string& source,
                const OutcomeSelection& s,
                sim::MissionOutcome* o);

}  // namespace ltsg::io::internal
