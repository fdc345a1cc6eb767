// SPDX-License-Identifier: MIT
#include "ltsg/common/check.hpp"

#include <string>

namespace ltsg::internal {

void ThrowInvalidArgument(const char* condition,
                          const std::string& message,
                          const char* file,
                          int line) {
  throw std::invalid_argument(std::string(file) + ":" + std::to_string(line) + ": check '" +
                              condition + "' failed: " + message);
}

}  // namespace ltsg::internal
