// SPDX-License-Identifier: MIT
// Run record files (README "Outputs", docs/campaigns.md): a record::RunRecord as
// runs/<gov>/run_<K>.json, a row of runs.csv and of results.h5 /runs. The outcome's fields are
// sim::OutcomeFields(); the record adds the run's identity around them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ltsg/record/run_record.hpp"

namespace ltsg::io {

std::filesystem::path RecordPath(const std::filesystem::path& dir,
                                 const std::string& governor,
                                 std::uint64_t run_index);
std::filesystem::path TrajectoryPath(const std::filesystem::path& dir,
                                     const std::string& governor,
                                     std::uint64_t run_index);

/// The text of a record file (timings included), ending with `record_sha256`, the checksum of
/// the rest.
std::string RunRecordFileText(const record::RunRecord& record);

/// Reads a record file. Throws InputError naming the file and the field on a bad record, and on
/// a `record_sha256` that does not match (an edited record); `require_checksum` refuses a
/// record without one (written by an older ltsg), as a resumed campaign does.
record::RunRecord ReadRunRecord(const std::string& path, bool require_checksum = false);
/// Same from text; `source` names it in error messages.
record::RunRecord ParseRunRecord(const std::string& text,
                                 const std::string& source,
                                 bool require_checksum = false);

/// Returns the deterministic fields of a record as canonical JSON text (for identity checks).
std::string DeterministicJson(const record::RunRecord& record);

/// results_sha256: the SHA-256 of the deterministic JSON of every record, governor by governor
/// in `governors` order, records in their order (timings excluded: the same scenario and seed
/// give the same hash on any machine and any number of threads).
std::string ResultsSha256(const std::vector<record::RunRecord>& records,
                          const std::vector<std::string>& governors);

/// Every record under dir/runs/<governor>/ for the given governors.
std::vector<record::RunRecord> ReadAllRecords(const std::filesystem::path& dir,
                                              const std::vector<std::string>& governors);

}  // namespace ltsg::io
