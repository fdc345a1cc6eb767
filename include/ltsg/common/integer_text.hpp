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
  // cppcheck-suppress invalidLifetime ; cppcheck 2.10 misreads a caller's string_view as dangling
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

/// Why `text` is not an integer in [min, max], as a message naming the value and the range; ""
/// when it is one.
template <typename T>
std::string IntegerRangeError(std::string_view text, T min, T max) {
  const std::optional<T> v = ParseInteger<T>(text);
  if (v && *v >= min && *v <= max) return "";
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
  std::string out;
  const std::string_view digits = text.empty() || text.front() != '-' ? text : text.substr(1);
  const bool integral = !digits.empty() && digits.find_first_not_of("0123456789") == digits.npos;
  if (text.empty()) {
    out.append("empty");
  } else if (v || integral) {
    out.append(text).append(" is out of range");
  } else {
    out.append(1, '"').append(text).append("\" is not an integer");
  }
  out.append(": expected an integer in [").append(std::to_string(min)).append(", ");
  out.append(std::to_string(max)).append("]");
  return out;
}

}  // namespace ltsg
