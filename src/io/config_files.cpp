// SPDX-License-Identifier: MIT
#include "ltsg/io/config_files.hpp"

#include <fmt/format.h>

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

config::Family LoadFamily(const std::string& path) {
  const std::string text = ReadConfigText(path);
  const std::string key = config::FamilyScenarioKey(text, path);
  std::filesystem::path base(key);
  if (base.is_relative()) base = std::filesystem::path(path).parent_path() / base;
  const std::string base_path = base.lexically_normal().string();
  std::string base_text;
  try {
    base_text = ReadConfigText(base_path);
  } catch (const InputError& e) {
    throw InputError(path, "family.scenario", fmt::format("{}: {}", base_path, e.reason()));
  }
  return config::ParseFamily(text, path, base_text, base_path);
}

bool IsFamilyFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  try {
    return config::IsFamilyText(ReadTextFile(path));
  } catch (const IoError&) {
    return false;
  }
}

config::TrainConfig LoadTrainConfig(const std::string& path) {
  return config::ParseTrainConfig(ReadConfigText(path), path);
}

config::HyperGrid LoadHyperGrid(const std::string& path) {
  return config::ParseHyperGrid(ReadConfigText(path), path);
}

}  // namespace ltsg::io
