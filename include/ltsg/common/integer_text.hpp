// SPDX-License-Identifier: MIT
// Integers read from text exactly: never saturated, truncated or wrapped (README, "Command line").
#pragma once

#include <charconv>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace ltsg {

/// The integer `text` spells in decimal, when it spells one that fits T: digits only (a leading
/// '-' for signed T), no spaces, no '+', no exponent, no fraction. nullopt otherwise.
template <typename T>
std::optional<T> ParseInteger(std::string_view text) {
  if (text.empty() || text.front() == '+') return std::nullopt;
  T v{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

/// Why `text` is not an integer in [min, max], as a message naming the value and the range; ""
/// when it is one.
template <typename T>
std::string IntegerRangeError(std::string_view text, T min, T max) {
  const std::string expected =
      "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  const std::optional<T> v = ParseInteger<T>(text);
  if (v && *v >= min && *v <= max) return "";
  if (text.empty()) return "empty: " + expected;
  const std::string_view digits = text.front() == '-' ? text.substr(1) : text;
  const bool integral = !digits.empty() && digits.find_first_not_of("0123456789") == digits.npos;
  if (v || integral) return std::string(text) + " is out of range: " + expected;
  return "\"" + std::string(text) + "\" is not an integer: " + expected;
}

}  // namespace ltsg
