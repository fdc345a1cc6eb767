// SPDX-License-Identifier: MIT
// libFuzzer target: campaign run records (JSON metadata read by merge, rerun and inspect).
#include <cstddef>
#include <cstdint>
#include <string>

#include "ltsg/common/errors.hpp"
#include "ltsg/run/campaign.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ltsg::record::RunRecord r = ltsg::io::ParseRunRecord(text, "fuzz.json");
    (void)ltsg::io::DeterministicJson(r);
  } catch (const ltsg::InputError&) {
  }
  return 0;
}
