// SPDX-License-Identifier: MIT
// The statistics of a campaign (docs/campaigns.md, "Summary statistics"): from the records to
// record::CampaignSummary, which io writes as summary.json.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ltsg/config/scenario.hpp"
#include "ltsg/io/campaign_summary.hpp"
#include "ltsg/io/run_record.hpp"

namespace ltsg::run {

/// Orders records by run index, then by the order of `governors` (the order of runs.csv,
/// results.h5 and results_sha256).
void SortRecords(std::vector<record::RunRecord>* records,
                 const std::vector<std::string>& governors);

/// Rates, Wilson intervals, means, percentiles and counter totals per governor, and
/// results_sha256, of `records` (any order) of a campaign of `runs` runs.
record::CampaignSummary SummarizeCampaign(const config::Scenario& scenario,
                                          std::uint64_t seed,
                                          int runs,
                                          const std::vector<std::string>& governors,
                                          std::vector<record::RunRecord> records);

}  // namespace ltsg::run
