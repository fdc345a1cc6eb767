// SPDX-License-Identifier: MIT
#include "ltsg/common/check.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

namespace ltsg::internal {
namespace {

#if !defined(__cpp_exceptions)
[[noreturn]] void Abort(const char* kind, const std::string& message) {
  std::fprintf(stderr, "ltsg: %s: %s\n", kind, message.c_str());
  std::abort();
}
#endif

}  // namespace

void ThrowInvalidArgument(const char* condition,
                          const std::string& message,
                          const char* file,
                          int line) {
  ThrowInvalidArgument(std::string(file) + ":" + std::to_string(line) + ": check '" + condition +
                       "' failed: " + message);
}

void ThrowInvalidArgument(const std::string& message) {
#if defined(__cpp_exceptions)
  throw std::invalid_argument(message);
#else
  Abort("invalid argument", message);
#endif
}

void ThrowRuntimeError(const std::string& message) {
#if defined(__cpp_exceptions)
  throw std::runtime_error(message);
#else
  Abort("runtime error", message);
#endif
}

}  // namespace ltsg::internal
