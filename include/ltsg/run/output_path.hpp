// SPDX-License-Identifier: MIT
// The one output-path policy of every writer (README, "Outputs"): where a command may write, and
// what it may replace. Each writer resolves its path here once, then locks and writes that path.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ltsg::run {

/// What a command writes at its output path.
enum class OutputShape { kFile, kDirectory };

/// Resolves the output `path` given with `flag` ("--out"), once:
/// - an empty path is refused;
/// - a symlink is followed to its final target, and the target is what is locked, staged beside
///   and replaced (the link itself is left as it is); a dangling link or a loop is refused;
/// - a path that exists and is not of `shape` (a device, FIFO or socket, or a directory where a
///   file is written, or the reverse) is refused: nothing but our own kind is ever replaced.
/// Throws InputError (exit 2) naming the path and the flag. Returns the path to use.
std::string ResolveOutput(const std::string& path, std::string_view flag, OutputShape shape);

/// A name taken from a scenario file as one path component of a default output path: every
/// character outside [A-Za-z0-9._+-] becomes '_', leading dots are dropped, "" is "unnamed". So
/// `scenario.name = "../../x"` names `out/_.._x-tsg`, never a directory outside `out/`.
std::string PathComponent(std::string_view name);

/// Throws InputError naming `flag` when any of `inputs` (files this command reads) lies inside
/// the output directory `dir`: replacing `dir` whole would delete them.
void CheckInputsOutside(const std::string& dir,
                        const std::vector<std::string>& inputs,
                        std::string_view flag);

/// True when `dir` does not exist or is an empty directory.
bool AbsentOrEmpty(const std::string& dir);

}  // namespace ltsg::run
