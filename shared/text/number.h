/// @file
/// The one strict number parser of the project (design.md §2 rule 6): a whole string or nothing,
/// locale-independent (std::from_chars), and an error that names the text that failed:
/// "'12x' is not a number", "'300' is outside 0..255". No spaces are skipped: a caller that
/// allows them trims first (trim(), split_list() and the CSV reader do). One leading '+' is
/// accepted, as C, YAML and every CSV writer accept it. No I/O, no state: any thread.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"

namespace vireo::text {

/// Which values other than finite numbers a caller accepts. The default everywhere is reject:
/// a configuration or a measurement never means NaN unless its format says so.
enum class NanPolicy {
  reject,     ///< finite numbers only; "nan" and "inf" are errors
  allow_nan,  ///< also "nan" (any case, also "-nan"), read as NaN (the estimates CSVs)
  allow_all,  ///< also "inf", "-inf", "infinity" (the fuzzy file formats round-trip them)
};

/// A decimal or exponent number ("1.5", "-2e-3", "+.5"), under `policy`. Not hex, not "1,5".
/// Fails with "'TEXT' is not a number", "'TEXT' is not a finite number" (NaN or inf refused) or
/// "'TEXT' is out of range" (beyond a double).
base::Result<double, std::string> parse_double(std::string_view text,
                                               NanPolicy policy = NanPolicy::reject);

/// A decimal integer ("12", "+3", "-1"; not "1e3", "1.0", "0x10") within [lo, hi]. Fails with
/// "'TEXT' is not an integer" or, beyond the bounds, "'TEXT' is outside LO..HI" ("is less than
/// LO" / "is more than HI" when only one bound is set).
base::Result<std::int64_t, std::string> parse_int64(
    std::string_view text, std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
    std::int64_t hi = std::numeric_limits<std::int64_t>::max());
/// parse_int64 narrowed to int; the bounds default to int's.
base::Result<int, std::string> parse_int(std::string_view text,
                                         int lo = std::numeric_limits<int>::min(),
                                         int hi = std::numeric_limits<int>::max());

/// `text` without leading and trailing spaces, tabs and carriage returns.
std::string_view trim(std::string_view text);

/// The pieces of a list ("1, 2,3"), each trimmed; "" gives one empty piece, "a,,b" three.
/// The views point into `text`.
std::vector<std::string_view> split_list(std::string_view text, char separator = ',');

/// A list of numbers ("0.1, 0.2, 3"), each under `policy`; the first bad piece's error.
base::Result<std::vector<double>, std::string> parse_doubles(std::string_view text,
                                                             NanPolicy policy = NanPolicy::reject,
                                                             char separator = ',');

}  // namespace vireo::text
