// SPDX-License-Identifier: MIT
// TOML text as the config module reads it (the scenario and the training files alike).
#pragma once

#include <toml++/toml.h>

#include <string>
#include <string_view>

namespace ltsg::config::internal {

/// Parses TOML text; a syntax error is an InputError naming `source`, the line and the column.
toml::table ParseToml(std::string_view text, const std::string& source);

}  // namespace ltsg::config::internal
