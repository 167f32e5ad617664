/// @file
/// One channel as CSV (docs/vireo-log.md, "export"): a header, then one row per message, the
/// first column log_time_ns. Numbers are copied as the JSON writes them (exact: the JSON holds
/// the shortest text that reads back to the value), null is an empty cell (pandas reads NaN),
/// strings are quoted as RFC 4180 says.
///
/// No JSON document is built per message: a scanner of the compact JSON walks the text along the
/// schema's column tree and copies each token into its cell (an hour of 50 Hz state exports in
/// well under a second).
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "logread/columns.h"
#include "logread/log.h"

namespace vireo::logread {

class CsvRows {
 public:
  /// Columns from the channel's JSON Schema.
  static base::Result<CsvRows, std::string> for_schema(std::string_view schema_json);

  /// Whether arrays make the columns depend on the messages (measure() them all first).
  bool needs_measuring() const { return has_arrays_; }
  /// Notes the length of every array in `json`; false when it is not JSON.
  bool measure(std::span<const std::uint8_t> json);
  /// "log_time_ns,<columns>\n"; fixes the columns (call after measuring).
  std::string header();
  /// One row appended to `out`; false (nothing appended) when `json` is not JSON.
  bool append_row(std::uint64_t log_time_ns, std::span<const std::uint8_t> json, std::string& out);

 private:
  struct Cell {
    const char* begin = nullptr;
    std::uint32_t size = 0;
    std::uint8_t kind = 0;  // 0 empty, 1 a token as written, 2 a JSON string's escaped content
  };
  ColumnNode root_;
  bool has_arrays_ = false;
  std::vector<Cell> cells_;
};

struct ExportStats {
  std::uint64_t rows = 0;
  std::vector<std::string> problems;  ///< messages that were not JSON, chunks not read
};

/// The channel on `topic` as CSV, given to `sink` in pieces. Errors: no such channel (naming the
/// channels there are), no usable schema.
base::Result<ExportStats, std::string> export_csv(
    const Log& log, std::string_view topic, const std::function<void(std::string_view)>& sink);

/// `text` (a JSON string's content, escapes undone) quoted for CSV: "..." with '"' doubled.
void append_csv_string(std::string_view escaped_json, std::string& out);

}  // namespace vireo::logread
