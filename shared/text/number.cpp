#include "text/number.h"

#include <charconv>
#include <cmath>

namespace vireo::text {
namespace {

// Appends: GCC 12 warns (-Wrestrict, a false positive) on "'" + std::string&&.
std::string quoted(std::string_view text) {
  std::string s(1, '\'');
  s += text;
  s += '\'';
  return s;
}

// The digits after one optional '+' ("+-1" and "+" stay invalid for from_chars).
std::string_view without_plus(std::string_view s) {
  if (s.size() > 1 && s.front() == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  return s;
}

// `below`: the value is under `lo` (else over `hi`).
std::string range_error(std::string_view text, bool below, std::int64_t lo, std::int64_t hi) {
  constexpr auto kMin = std::numeric_limits<std::int64_t>::min();
  constexpr auto kMax = std::numeric_limits<std::int64_t>::max();
  if (below && hi == kMax && lo != kMin)
    return quoted(text) + " is less than " + std::to_string(lo);
  if (!below && lo == kMin && hi != kMax)
    return quoted(text) + " is more than " + std::to_string(hi);
  return quoted(text) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi);
}

}  // namespace

base::Result<double, std::string> parse_double(std::string_view text, NanPolicy policy) {
  const std::string_view s = without_plus(text);
  double v = 0;
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || p != end || ec == std::errc::invalid_argument) {
    return quoted(text) + " is not a number";
  }
  if (ec != std::errc{}) return quoted(text) + " is out of range";
  const bool allowed = std::isfinite(v) || (std::isnan(v) && policy != NanPolicy::reject) ||
                       (std::isinf(v) && policy == NanPolicy::allow_all);
  if (!allowed) return quoted(text) + " is not a finite number";
  return v;
}

base::Result<std::int64_t, std::string> parse_int64(std::string_view text, std::int64_t lo,
                                                    std::int64_t hi) {
  const std::string_view s = without_plus(text);
  std::int64_t v = 0;
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || p != end || ec == std::errc::invalid_argument) {
    return quoted(text) + " is not an integer";
  }
  if (ec != std::errc{}) return range_error(text, s.front() == '-', lo, hi);
  if (v < lo || v > hi) return range_error(text, v < lo, lo, hi);
  return v;
}

base::Result<int, std::string> parse_int(std::string_view text, int lo, int hi) {
  auto v = parse_int64(text, lo, hi);
  if (!v) return v.error();
  return static_cast<int>(*v);
}

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_list(std::string_view text, char separator) {
  std::vector<std::string_view> out;
  for (;;) {
    const std::size_t at = text.find(separator);
    out.push_back(trim(text.substr(0, at)));
    if (at == std::string_view::npos) return out;
    text.remove_prefix(at + 1);
  }
}

base::Result<std::vector<double>, std::string> parse_doubles(std::string_view text,
                                                             NanPolicy policy, char separator) {
  std::vector<double> out;
  for (const std::string_view piece : split_list(text, separator)) {
    auto v = parse_double(piece, policy);
    if (!v) return v.error();
    out.push_back(*v);
  }
  return out;
}

}  // namespace vireo::text
