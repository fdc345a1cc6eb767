// SPDX-License-Identifier: MIT
// Physical constants (SPEC §1).
#pragma once

#include <numbers>

namespace ltsg::astro {

/// Earth's gravitational parameter (paper §V).
inline constexpr double kEarthMu_km3_s2 = 398600.4418;
inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace ltsg::astro
