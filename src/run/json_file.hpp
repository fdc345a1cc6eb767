// SPDX-License-Identifier: MIT
// A JSON file of a campaign directory (manifest.json), read whole (internal to run).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"

namespace ltsg::run::internal {

/// The JSON of `path`; InputError naming the file when it is not JSON.
inline nlohmann::ordered_json ReadJsonFile(const std::filesystem::path& path) {
  try {
    return nlohmann::ordered_json::parse(io::ReadTextFile(path.string()));
  } catch (const nlohmann::ordered_json::exception& e) {
    throw InputError(path.string(), "", std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace ltsg::run::internal
