// SPDX-License-Identifier: MIT
// Shared test fixtures: the shipped scenarios and their models, built once per test binary.
#pragma once

#include <string>

#include "ltsg/config/scenario.hpp"
#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"

namespace ltsg::testing {

/// Returns the path of a file under the source tree, e.g. "scenarios/leo.toml".
std::string SourcePath(const std::string& relative);

/// Returns the shipped scenario `name` ("leo", "molniya", "leo_strict_docking"), loaded once.
const config::Scenario& ShippedScenario(const std::string& name);

/// Returns the closed-loop model of a shipped scenario, built once and shared.
const governor::ClosedLoopModel& ShippedModel(const std::string& name);

/// Returns the terminal certificate of a shipped scenario, built once and shared.
const governor::TerminalCertificate& ShippedCertificate(const std::string& name);

/// Nominal Deputy state of a shipped scenario at step 0.
State NominalDeputy(const std::string& name);

/// LTSG_TEST_SCALE (default 1, clamped to [0.01, 100]): the factor on the samples of the
/// property tests (the sanitizer pass runs them at 0.1).
double TestScale();

/// n cases scaled by TestScale(), at least `at_least`.
int ScaledCases(int n, int at_least = 2);

}  // namespace ltsg::testing
