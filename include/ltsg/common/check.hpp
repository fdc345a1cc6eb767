// SPDX-License-Identifier: MIT
// Precondition checks for the public API (STYLE §4.2): throw std::invalid_argument, never abort.
#pragma once

#include <stdexcept>
#include <string>

namespace ltsg::internal {
[[noreturn]] void ThrowInvalidArgument(const char* condition,
                                       const std::string& message,
                                       const char* file,
                                       int line);
}  // namespace ltsg::internal

/// Throws std::invalid_argument naming the condition when it does not hold.
#define LTSG_CHECK_ARG(cond, msg)                                                          \
  do {                                                                                     \
    if (!(cond)) ::ltsg::internal::ThrowInvalidArgument(#cond, (msg), __FILE__, __LINE__); \
  } while (false)

/// Throws std::invalid_argument "expected N, got M" when a size does not match.
#define LTSG_CHECK_SIZE(got, expected, hint)                                           \
  do {                                                                                 \
    if ((got) != (expected))                                                           \
      ::ltsg::internal::ThrowInvalidArgument(#got " == " #expected,                    \
                                             std::string(hint) + ": expected " +       \
                                                 std::to_string(expected) + ", got " + \
                                                 std::to_string(got),                  \
                                             __FILE__, __LINE__);                      \
  } while (false)
