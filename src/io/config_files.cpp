// SPDX-License-Identifier: MIT
#include "ltsg/io/config_files.hpp"

#include <filesystem>

#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"

namespace ltsg::io {
namespace {

// The text of a TOML input file: it exists, is a regular file and can be read.
std::string ReadConfigText(const std::string& path) {
  CheckExists(path, ExitCode::kInput);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "", "is a directory, expected a TOML file");
  try {
    return ReadTextFile(path);
  } catch (const IoError&) {
    throw InputError(path, "", "cannot be opened for reading");
  }
}

}  // namespace

config::Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  return config::ParseScenario(ReadConfigText(path), path, overrides);
}

config::TrainConfig LoadTrainConfig(const std::string& path) {
  return config::ParseTrainConfig(ReadConfigText(path), path);
}

config::HyperGrid LoadHyperGrid(const std::string& path) {
  return config::ParseHyperGrid(ReadConfigText(path), path);
}

}  // namespace ltsg::io
