// SPDX-License-Identifier: MIT
// Reading JSON files of io with checks (internal): parse errors and out-of-range integers are
// InputError naming the file and the key.
#pragma once

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <string>

#include "ltsg/common/errors.hpp"

namespace ltsg::io::internal {

/// The JSON of `text`, read from `source`.
inline nlohmann::ordered_json ParseJson(const std::string& text, const std::string& source) {
  try {
    return nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::ordered_json::exception& e) {
    throw InputError(source, "", std::string("not valid JSON: ") + e.what());
  }
}

/// The same, which must be an object.
inline nlohmann::ordered_json ParseJsonObject(const std::string& text, const std::string& source) {
  nlohmann::ordered_json j = ParseJson(text, source);
  if (!j.is_object()) throw InputError(source, "", "expected a JSON object");
  return j;
}

/// `v` as an integer in [lo, hi], checked before conversion: nlohmann's get<> of a float into
/// an integer is undefined behaviour (found by record_fuzzer).
inline long long JsonInteger(const nlohmann::ordered_json& v,
                             const std::string& source,
                             const std::string& key,
                             long long lo,
                             long long hi) {
  if (!v.is_number_integer()) throw InputError(source, key, "expected an integer, got " + v.dump());
  if (v.is_number_unsigned() ? v.get<unsigned long long>() > static_cast<unsigned long long>(hi)
                             : (v.get<long long>() < lo || v.get<long long>() > hi))
    throw InputError(source, key, fmt::format("{} is outside [{}, {}]", v.dump(), lo, hi));
  return v.is_number_unsigned() ? static_cast<long long>(v.get<unsigned long long>())
                                : v.get<long long>();
}

}  // namespace ltsg::io::internal
