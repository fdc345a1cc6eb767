// SPDX-License-Identifier: MIT
// The initial time shift (SPEC §5): closest point of the Chief orbit on the approach side,
// then away from 0 until a prediction verifies.
#pragma once

#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/governor/tsg_options.hpp"
#include "ltsg/governor/update_summary.hpp"

namespace ltsg::governor {

/// Finds the initial shift (SPEC §5): the closest Chief-orbit point within half a period on
/// the approach side (position distance), then away from 0 in steps of initial_search_step_s
/// until a prediction is feasible. Infeasible (feasible = false, with a message) when nothing
/// within half a period verifies. A start inside the contact radius is docked: t_back = 0.
InitialShiftSummary FindInitialShift(const ClosedLoopModel& model,
                                     long k0,
                                     const State& deputy,
                                     const TsgOptions& options,
                                     const TerminalCertificate* certificate = nullptr);

}  // namespace ltsg::governor
