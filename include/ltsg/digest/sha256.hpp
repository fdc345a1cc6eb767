// SPDX-License-Identifier: MIT
// SHA-256 (FIPS 180-4) through OpenSSL's EVP interface: scenario hashes, file digests in
// manifests, and the streamed hash of trajectories (docs/results.md, "Trajectory hash").
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace ltsg::digest {

/// Incremental SHA-256: Update() any number of times, then HexDigest() once.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(Sha256&&) noexcept;
  Sha256& operator=(Sha256&&) noexcept;
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void Update(const void* data, std::size_t bytes);
  void Update(std::string_view data) { Update(data.data(), data.size()); }
  /// The digest of everything passed to Update, as 64 lowercase hex characters. Ends the hash:
  /// a further Update or HexDigest throws std::logic_error.
  std::string HexDigest();

 private:
  struct Context;
  std::unique_ptr<Context> ctx_;
};

/// Returns the SHA-256 digest of `data` as 64 lowercase hex characters.
std::string Sha256Hex(std::string_view data);

}  // namespace ltsg::digest
