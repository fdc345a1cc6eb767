// SPDX-License-Identifier: MIT
// libFuzzer target: model.json, the metadata of a model directory (read by --governor ltsg).
// Anything but an InputError escaping, or a crash, is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "ltsg/common/errors.hpp"
#include "ltsg/io/model_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ltsg::learn::PredictorModel m = ltsg::io::ParseModelManifest(text, "fuzz/model.json");
    (void)m.Layout().Select(true, 1.0);
  } catch (const ltsg::InputError&) {
  }
  return 0;
}
