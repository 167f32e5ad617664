/// @file
/// One `--estimates` CSV (design.md §3.1): a header, then one row per processed frame, flushed
/// at least every half second so a crash loses little.
///
/// Thread-safety: one thread writes one file.
#pragma once

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "base/result.h"

namespace vireo::runtime {

class CsvFile {
 public:
  /// Creates (truncates) DIR/name with `header` (no newline); the reason names the path.
  static base::Result<std::unique_ptr<CsvFile>, std::string> create(
      const std::filesystem::path& dir, const std::string& name, const std::string& header);
  ~CsvFile();
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;

  /// Appends `row` and a newline.
  void write(const std::string& row);
  /// Empty while all is well; the first write error otherwise.
  const std::string& error() const { return error_; }

 private:
  CsvFile(std::FILE* f, std::filesystem::path path) : f_(f), path_(std::move(path)) {}
  std::FILE* f_;
  std::filesystem::path path_;
  std::int64_t last_flush_ns_ = 0;
  std::string error_;
};

/// "%.9g" of a double, "nan" for NaN: enough digits to read the value back.
std::string csv_number(double v);
/// Free text (a reason) as one field: commas, quotes and newlines become ';'.
std::string csv_text(std::string text);

}  // namespace vireo::runtime
