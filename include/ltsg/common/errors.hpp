// SPDX-License-Identifier: MIT
// Errors for bad external input (STYLE §4.1) and the exit codes the CLI maps them to.
#pragma once

#include <stdexcept>
#include <string>

namespace ltsg {

/// Process exit codes of the `ltsg` program, one per error class.
enum class ExitCode : int {
  kOk = 0,
  kRuntime = 1,        // unexpected failure inside the program
  kInput = 2,          // scenario file, command-line flag or initial condition
  kModel = 3,          // learned-model file
  kDataset = 4,        // dataset file
  kIo = 5,             // cannot read or write a file
  kMissionFailed = 6,  // --fail-on-mission-failure: a mission flown did not succeed
};

/// Bad external input: names the file, the field and the reason, as
/// "scenario.toml: deputy.u_max_km_s2 = -1: must be > 0".
class InputError : public std::runtime_error {
 public:
  InputError(std::string file,
             std::string field,
             std::string reason,
             ExitCode code = ExitCode::kInput)
      : std::runtime_error(Format(file, field, reason)),
        file_(std::move(file)),
        field_(std::move(field)),
        reason_(std::move(reason)),
        code_(code) {}

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }
  ExitCode code() const { return code_; }

 private:
  static std::string Format(const std::string& file,
                            const std::string& field,
                            const std::string& reason) {
    std::string s = file;
    if (!field.empty()) s += (s.empty() ? "" : ": ") + field;
    return s + ": " + reason;
  }
  std::string file_, field_, reason_;
  ExitCode code_;
};

/// A file could not be read or written (exit code 5).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ltsg
