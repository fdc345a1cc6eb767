// SPDX-License-Identifier: MIT
// libFuzzer target: dataset parts (<out>.parts/traj_K.bin, read when a dataset is assembled).
// An input whose first byte is even gets its correct SHA-256 trailer appended, so the decoder
// behind the checksum is reached as well as the checksum itself.
#include <cstddef>
#include <cstdint>
#include <string>

#include "ltsg/common/errors.hpp"
#include "ltsg/digest/sha256.hpp"
#include "ltsg/io/dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (size > 0 && data[0] % 2 == 0) bytes += ltsg::digest::Sha256Hex(bytes);
  try {
    const ltsg::io::TrajectorySamples s = ltsg::io::ParseDatasetPart(bytes, "fuzz.bin", 0);
    (void)s;
  } catch (const ltsg::InputError&) {
  }
  return 0;
}
