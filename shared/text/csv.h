/// @file
/// The one CSV reader of the project: a header row naming the columns (or none, for formats whose
/// columns are fixed), then rows of fields split on commas, with the line each came from, so that
/// errors name the file, the line, the column and the value, in text::yaml's form:
/// "stereo.csv:12: field 'z_m': 'abc' is not a number".
///
/// The dialect: fields are trimmed of spaces and tabs; CRLF and LF line ends; a last line
/// without a newline; blank lines skipped; a field may be double-quoted ("a,b", "" for a quote)
/// but not span lines; optional comment lines (EuRoC's "#timestamp [ns],..."). Numbers are read
/// with text/number.h under the caller's NanPolicy. A reader or table is used by one thread.
#pragma once

#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "text/number.h"

namespace vireo::text {

struct CsvOptions {
  bool header = true;  ///< the first row that is not a comment names the columns
  char comment = 0;    ///< lines whose first non-space character is this are skipped; 0: none
};

struct CsvRow {
  int line = 0;  ///< 1-based line of the text
  std::vector<std::string> fields;
};

/// The fields of one line ("a, \"b,c\",d" -> a | b,c | d), or why not ("unterminated quote").
base::Result<std::vector<std::string>, std::string> split_csv_line(std::string_view line);

/// Where the rows come from and what their columns are called; the errors about them.
struct CsvColumns {
  std::string source;              ///< the file name the messages start with
  int header_line = 0;             ///< 0 when there is no header
  std::vector<std::string> names;  ///< the header's fields, or names a headerless caller sets

  /// The index of column `name`.
  std::optional<std::size_t> find(std::string_view name) const;
  /// The index of column `name`, or "SOURCE:LINE: no column 'name'" (the header's line).
  base::Result<std::size_t, std::string> require(std::string_view name) const;
  /// "SOURCE:LINE: field 'NAME': REASON" for column `column` (named from `names`, or "column
  /// N", 1-based, beyond them); "SOURCE:LINE: REASON" when `column` is npos.
  std::string message(int line, std::size_t column, std::string_view reason) const;

  /// Field `column` of `row` as a number under `policy`.
  base::Result<double, std::string> number(const CsvRow& row, std::size_t column,
                                           NanPolicy policy = NanPolicy::reject) const;
  /// Field `column` of `row` as an integer in [lo, hi].
  base::Result<std::int64_t, std::string> integer(
      const CsvRow& row, std::size_t column,
      std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
      std::int64_t hi = std::numeric_limits<std::int64_t>::max()) const;
};

/// Reads rows one at a time from a stream (which it does not own and must outlive it), for
/// input that should not be held whole (a pipe into vireo-fuzzy eval).
class CsvReader {
 public:
  CsvReader(std::istream& in, std::string source, CsvOptions options = {});
  /// Reads the header when the options ask for one: "SOURCE: empty" without one. Call once,
  /// before next().
  std::optional<std::string> start();
  /// The next row; nullopt at the end; or the error ("SOURCE:LINE: unterminated quote").
  base::Result<std::optional<CsvRow>, std::string> next();
  const CsvColumns& columns() const { return columns_; }

 private:
  std::istream& in_;
  CsvOptions options_;
  CsvColumns columns_;
  int line_ = 0;
};

struct CsvTable {
  CsvColumns columns;
  std::vector<CsvRow> rows;
};

/// A whole CSV text.
base::Result<CsvTable, std::string> parse_csv(std::string_view text, std::string source,
                                              CsvOptions options = {});
/// A whole CSV stream.
base::Result<CsvTable, std::string> read_csv(std::istream& in, std::string source,
                                             CsvOptions options = {});

}  // namespace vireo::text
