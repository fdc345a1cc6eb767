// SPDX-License-Identifier: MIT
// libFuzzer target: the scenario parser must turn any bytes into a Scenario or an InputError;
// any other exception, crash or sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "ltsg/common/errors.hpp"
#include "ltsg/config/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const ltsg::config::Scenario s = ltsg::config::ParseScenario(text, "fuzz.toml");
    // A parsed scenario must round-trip through its resolved form.
    if (ltsg::config::ParseScenario(s.resolved_toml, "resolved.toml").hash != s.hash)
      __builtin_trap();
  } catch (const ltsg::InputError&) {
  }
  return 0;
}
