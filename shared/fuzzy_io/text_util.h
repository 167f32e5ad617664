/// @file
/// Small text helpers shared by the FLL and FIS readers (internal to fuzzy_io).
#pragma once

#include <charconv>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzy/definition.h"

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

/// A whole-string number: decimals, exponents, nan, inf, -inf.
inline std::optional<double> to_number(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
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
