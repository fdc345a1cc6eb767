// SPDX-License-Identifier: MIT
// SHA-256 (FIPS 180-4) for scenario hashes and file digests in manifests.
#pragma once

#include <string>
#include <string_view>

namespace ltsg::io {

/// Returns the SHA-256 digest of `data` as 64 lowercase hex characters.
std::string Sha256Hex(std::string_view data);

}  // namespace ltsg::io
