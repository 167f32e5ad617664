/// @file
/// Small text helpers shared by the FLL and FIS readers (internal to fuzzy_io).
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzy/definition.h"
#include "fuzzy/problem.h"
#include "text/number.h"

namespace vireo::fuzzy_io::detail {

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

inline std::vector<std::string_view> lines(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == '\n') {
      out.push_back(text.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

inline std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

/// The offset of the first byte of `s` that does not start well-formed UTF-8 (RFC 3629: no
/// overlong forms, no surrogates, nothing above U+10FFFF, no cut-off sequence), or npos. The
/// readers refuse such text: names and descriptions end up in JSON, which is UTF-8 only.
inline std::size_t invalid_utf8_at(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t more = 0;                // continuation bytes
    unsigned char lo = 0x80, hi = 0xBF;  // the range of the first continuation byte
    if (c < 0x80) {
      ++i;
      continue;
    }
    if (c >= 0xC2 && c <= 0xDF) {
      more = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      more = 2;
      if (c == 0xE0) lo = 0xA0;  // overlong
      if (c == 0xED) hi = 0x9F;  // surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
      more = 3;
      if (c == 0xF0) lo = 0x90;  // overlong
      if (c == 0xF4) hi = 0x8F;  // above U+10FFFF
    } else {
      return i;
    }
    for (std::size_t k = 1; k <= more; ++k) {
      if (i + k >= s.size()) return i;
      const auto b = static_cast<unsigned char>(s[i + k]);
      if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) return i;
    }
    i += more + 1;
  }
  return std::string_view::npos;
}

/// "invalid UTF-8 at byte offset 23 (0xE9)": `offset` counts from the start of the text.
inline std::string invalid_utf8_message(std::size_t offset, unsigned char byte) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  return std::string("invalid UTF-8 at byte offset ") + std::to_string(offset) + " (0x" +
         kHex[byte >> 4] + kHex[byte & 15] + ")";
}

/// A whole-string number, trimmed: decimals, exponents, nan, inf, -inf (text::parse_double,
/// which the file formats' own messages replace).
inline std::optional<double> to_number(std::string_view s) {
  const auto v = vireo::text::parse_double(trim(s), vireo::text::NanPolicy::allow_all);
  if (!v) return std::nullopt;
  return *v;
}

/// A whole-string decimal integer, trimmed: "12", "+3", "-1"; not "1e9", "1.0" or "nan". Read
/// into 64 bits, so callers range-check before narrowing; nullopt beyond them too.
inline std::optional<long long> to_integer(std::string_view s) {
  const auto v = vireo::text::parse_int64(trim(s));
  if (!v) return std::nullopt;
  return *v;
}

/// For a problem with a value that is not an integer in [lo, hi]: limit_exceeded when it is a
/// whole number above hi (too many of something), syntax otherwise.
inline vireo::fuzzy::ProblemCode out_of_range_code(std::string_view s, long long hi) {
  const auto x = to_number(s);
  const bool too_many = x && std::isfinite(*x) && *x == std::floor(*x) && *x > hi;
  return too_many ? vireo::fuzzy::ProblemCode::limit_exceeded : vireo::fuzzy::ProblemCode::syntax;
}

inline std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

/// Notes for what FLL and FIS have no place for.
inline void lost_on_export(const vireo::fuzzy::Definition& d, const char* format,
                           std::vector<std::string>& notes) {
  std::string units;
  auto add = [&](const vireo::fuzzy::Variable& v) {
    if (v.unit.empty()) return;
    if (!units.empty()) units += ", ";
    units += v.name;
    units += " [";
    units += v.unit;
    units += "]";
  };
  for (const auto& v : d.inputs) add(v);
  for (const auto& v : d.outputs) add(v);
  if (!units.empty()) notes.push_back(std::string(format) + " has no units: " + units);
  if (d.version != 1) {
    notes.push_back(std::string(format) + " has no version: " + std::to_string(d.version) +
                    " is not kept");
  }
  bool layouts = false;
  for (const auto& v : d.inputs) layouts = layouts || v.layout.has_value();
  for (const auto& v : d.outputs) layouts = layouts || v.layout.has_value();
  if (layouts) notes.push_back("term layouts are written as the terms they make");
}

}  // namespace vireo::fuzzy_io::detail
