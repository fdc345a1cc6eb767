// SPDX-License-Identifier: MIT
// CCSDS Orbit Ephemeris Messages (docs/results.md, "CCSDS OEM"): the Chief, the Deputy and the
// virtual target of one flown mission in OEM 2.0 KVN (CCSDS 502.0-B-3 keywords), time-tagged
// from the scenario's epoch, for GMAT, STK, Orekit and visualizers.
#pragma once

#include <string>

#include "ltsg/config/scenario.hpp"
#include "ltsg/record/trajectory_table.hpp"

namespace ltsg::io {

/// Returns the OEM text of a trajectory: one segment per object (CHIEF, DEPUTY, VIRTUAL TARGET;
/// the target only where it is defined), km and km/s in the scenario's inertial frame, time tags
/// scenario.epoch + t_s in its time scale. CREATION_DATE is the time of writing, or
/// SOURCE_DATE_EPOCH when set (reproducible files). Throws InputError naming scenario.epoch
/// when the scenario has none.
std::string OemText(const config::Scenario& scenario,
                    const std::string& governor,
                    const record::TrajectoryTable& table);

}  // namespace ltsg::io
