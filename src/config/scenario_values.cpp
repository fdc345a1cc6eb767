// SPDX-License-Identifier: MIT
// The values a scenario key holds, how they are written back, and the checks of one value.
#include <fmt/format.h>

#include <variant>

#include "config/scenario_internal.hpp"

namespace ltsg::config::internal {

const char* KindName(Kind k) {
  switch (k) {
    case Kind::kDouble:
      return "float";
    case Kind::kInt:
      return "integer";
    case Kind::kBool:
      return "boolean";
    case Kind::kString:
      return "string";
    case Kind::kVec3:
      return "array of 3 floats";
    case Kind::kVec6:
      return "array of 6 floats";
  }
  return "?";
}

std::string FormatDouble(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep TOML floats floats
  return s;
}

std::string FormatValue(const Value& v) {
  struct Visitor {
    std::string operator()(double d) const { return FormatDouble(d); }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const {
      std::string out = "\"";
      for (char c : s) {
        if (c == '"' || c == '\\') {
          out += '\\';
          out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
        } else {
          out += c;
        }
      }
      return out + "\"";
    }
    std::string operator()(const std::vector<double>& a) const {
      std::string out = "[";
      for (std::size_t i = 0; i < a.size(); ++i) out += (i ? ", " : "") + FormatDouble(a[i]);
      return out + "]";
    }
  };
  return std::visit(Visitor{}, v);
}

// ---- range checks ----
Check Gt(double lo) {
  return [lo](const Value& v) -> std::string {
    const double d =
        std::holds_alternative<double>(v) ? std::get<double>(v) : double(std::get<std::int64_t>(v));
    return d > lo ? "" : fmt::format("must be > {}", lo);
  };
}
Check Ge(double lo) {
  return [lo](const Value& v) -> std::string {
    const double d =
        std::holds_alternative<double>(v) ? std::get<double>(v) : double(std::get<std::int64_t>(v));
    return d >= lo ? "" : fmt::format("must be >= {}", lo);
  };
}
Check Open(double lo, double hi) {
  return [lo, hi](const Value& v) -> std::string {
    const double d =
        std::holds_alternative<double>(v) ? std::get<double>(v) : double(std::get<std::int64_t>(v));
    return d > lo && d < hi ? "" : fmt::format("must be in ({}, {})", lo, hi);
  };
}
Check Closed(double lo, double hi) {
  return [lo, hi](const Value& v) -> std::string {
    const double d =
        std::holds_alternative<double>(v) ? std::get<double>(v) : double(std::get<std::int64_t>(v));
    return d >= lo && d <= hi ? "" : fmt::format("must be in [{}, {}]", lo, hi);
  };
}
Check AllGe(double lo) {
  return [lo](const Value& v) -> std::string {
    for (double d : std::get<std::vector<double>>(v))
      if (!(d >= lo)) return fmt::format("every entry must be >= {}", lo);
    return "";
  };
}
Check AllGt(double lo) {
  return [lo](const Value& v) -> std::string {
    for (double d : std::get<std::vector<double>>(v))
      if (!(d > lo)) return fmt::format("every entry must be > {}", lo);
    return "";
  };
}
Check IntIn(std::int64_t lo, std::int64_t hi, const char* why) {
  return [lo, hi, why](const Value& v) -> std::string {
    const std::int64_t i = std::get<std::int64_t>(v);
    if (i >= lo && i <= hi) return "";
    return fmt::format("must be in [{}, {}]{}{}", lo, hi, why ? ": " : "", why ? why : "");
  };
}
Check OneOf(std::vector<std::string> options) {
  return [options = std::move(options)](const Value& v) -> std::string {
    const auto& s = std::get<std::string>(v);
    for (const auto& o : options)
      if (s == o) return "";
    std::string all;
    for (const auto& o : options) all += (all.empty() ? "\"" : ", \"") + o + "\"";
    return "must be one of " + all;
  };
}
Check NonEmpty() {
  return [](const Value& v) -> std::string {
    return std::get<std::string>(v).empty() ? "must not be empty" : "";
  };
}
Check Any() {
  return [](const Value&) { return std::string(); };
}

toml::table ParseToml(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(source, "",
                     fmt::format("TOML syntax error at line {}, column {}: {}", b.line, b.column,
                                 e.description()));
  }
}

}  // namespace ltsg::config::internal
