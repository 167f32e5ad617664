/// @file
/// The CSV tables vireo-score reads (the agent's --estimates files): a header row naming the
/// columns, then one row per frame. Errors name the file, line and column.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/result.h"

namespace vireo::score {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> line_of;  ///< file line of each row (1 = the header)
};

/// Reads `path`; fails when it cannot be read, is empty, or lacks a column in `needed`.
base::Result<Table, std::string> read_table(const std::string& path,
                                            const std::vector<std::string>& needed);

/// Numbers by column name.
class Columns {
 public:
  Columns(const Table& t, std::string path) : t_(t), path_(std::move(path)) {}
  /// The number in column `name` (one of the table's) of row `r`; "nan" reads as NaN; otherwise
  /// the reason ("FILE:12: roll_rad: 'x' is not a number").
  base::Result<double, std::string> number(std::size_t r, const std::string& name) const;
  /// A timestamp: a non-negative integer of ns, as the agent writes them; "nan", "inf" or
  /// "1e30" would be undefined as an int64 ("FILE:12: timestamp_ns: 'nan' is not a time (an
  /// integer of ns, 0 or more)").
  base::Result<std::int64_t, std::string> stamp_ns(std::size_t r, const std::string& name) const;
  bool has(const std::string& name) const;

 private:
  const Table& t_;
  std::string path_;
};

}  // namespace vireo::score
