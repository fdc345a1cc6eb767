// SPDX-License-Identifier: MIT
// Precondition checks for the public API (STYLE §4.2): throw std::invalid_argument, never abort.
// Built without exceptions (-fno-exceptions, the flight profile, docs/flight.md) they print the
// message to stderr and abort instead; the flight loader checks its inputs before any of them.
#pragma once

#include <stdexcept>
#include <string>

namespace ltsg::internal {
[[noreturn]] void ThrowInvalidArgument(const char* condition,
                                       const std::string& message,
                                       const char* file,
                                       int line);
/// Throws std::invalid_argument(message) (without exceptions: prints it and aborts).
[[noreturn]] void ThrowInvalidArgument(const std::string& message);
/// Throws std::runtime_error(message) (without exceptions: prints it and aborts).
[[noreturn]] void ThrowRuntimeError(const std::string& message);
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
