// SPDX-License-Identifier: MIT
// A campaign's summary.json (docs/campaigns.md, "Summary statistics"): record::CampaignSummary
// written and read through its field table, record::GovernorFields().
#pragma once

#include <string>

#include "ltsg/record/campaign_summary.hpp"

namespace ltsg::io {

/// One governor's object of summary.json (report.json carries it too).
std::string GovernorSummaryJson(const record::GovernorSummary& governor);
/// summary.json's text.
std::string CampaignSummaryJson(const record::CampaignSummary& summary);
/// Reads summary.json (InputError naming the file and the key on a bad one; counters it lacks,
/// from an older ltsg, read as 0).
record::CampaignSummary ReadCampaignSummary(const std::string& path);
record::CampaignSummary ParseCampaignSummary(const std::string& text, const std::string& source);

}  // namespace ltsg::io
