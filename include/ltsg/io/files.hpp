// SPDX-License-Identifier: MIT
// Reading input files safely and naming the program in manifests (README "Outputs").
#pragma once

#include <cstdint>
#include <string>

#include "ltsg/common/errors.hpp"

namespace ltsg::io {

/// Largest scenario, configuration, manifest or record file read whole, bytes (the shipped ones
/// are under 10 KB; a model's weights are read in full too, hence the margin).
inline constexpr std::uintmax_t kMaxTextFileBytes = 64u << 20;

/// Throws InputError (with `code`) unless `path` is a regular file of at most max_bytes: a FIFO,
/// a device or a directory is refused at once, before anything opens it (an open would block or
/// read for ever).
void CheckRegularFile(const std::string& path,
                      ExitCode code,
                      std::uintmax_t max_bytes = kMaxTextFileBytes);

/// Reads a whole regular file (CheckRegularFile first). Throws IoError when it cannot be opened.
std::string ReadTextFile(const std::string& path, ExitCode code = ExitCode::kInput);

/// The program's identity for manifests, as a JSON object: program, version, git commit,
/// compiler, build type.
std::string ProgramIdentityJson();

}  // namespace ltsg::io
