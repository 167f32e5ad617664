/// @file
/// The CSV tables vireo-score reads (the agent's --estimates files): a header row naming the
/// columns, then one row per frame, read with text::read_csv. Errors name the file, line and
/// column in text::CsvColumns' form ("FILE:12: field 'roll_rad': 'x' is not a number").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/result.h"
#include "text/csv.h"

namespace vireo::score {

using Table = text::CsvTable;

/// Reads `path`; fails when it cannot be read, is empty, or lacks a column in `needed`.
base::Result<Table, std::string> read_table(const std::string& path,
                                            const std::vector<std::string>& needed);

/// Numbers by column name.
class Columns {
 public:
  explicit Columns(const Table& t) : t_(t) {}
  /// The number in column `name` (one of the table's) of row `r`; "nan" reads as NaN (the agent
  /// writes it for an invalid estimate), "inf" does not; otherwise the reason
  /// ("FILE:12: field 'roll_rad': 'x' is not a number").
  base::Result<double, std::string> number(std::size_t r, const std::string& name) const;
  /// A timestamp: a non-negative integer of ns, as the agent writes them; "nan", "inf" or
  /// "1e30" would be undefined as an int64 ("FILE:12: field 'timestamp_ns': 'nan' is not a time
  /// (an integer of ns, 0 or more)").
  base::Result<std::int64_t, std::string> stamp_ns(std::size_t r, const std::string& name) const;
  bool has(const std::string& name) const { return t_.columns.find(name).has_value(); }
  std::size_t rows() const { return t_.rows.size(); }

 private:
  const Table& t_;
};

}  // namespace vireo::score
