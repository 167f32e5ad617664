#include "runtime/csv_file.h"

#include <cerrno>
#include <cmath>
#include <cstring>

#include "link/link.h"

namespace vireo::runtime {

base::Result<std::unique_ptr<CsvFile>, std::string> CsvFile::create(
    const std::filesystem::path& dir, const std::string& name, const std::string& header) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return dir.string() + ": cannot create: " + ec.message();
  const auto path = dir / name;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return path.string() + ": cannot write: " + std::strerror(errno);
  std::unique_ptr<CsvFile> file(new CsvFile(f, path));
  file->write(header);
  return file;
}

CsvFile::~CsvFile() {
  if (std::fclose(f_) != 0 && error_.empty()) error_ = path_.string() + ": close failed";
}

void CsvFile::write(const std::string& row) {
  if (std::fputs(row.c_str(), f_) < 0 || std::fputc('\n', f_) == EOF) {
    if (error_.empty()) error_ = path_.string() + ": write failed: " + std::strerror(errno);
    return;
  }
  const std::int64_t now = link::steady_now_ns();
  if (now - last_flush_ns_ >= 500'000'000) {
    std::fflush(f_);
    last_flush_ns_ = now;
  }
}

std::string csv_number(double v) {
  if (std::isnan(v)) return "nan";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

std::string csv_text(std::string text) {
  for (char& c : text) {
    if (c == ',' || c == '"' || c == '\n') c = ';';
  }
  return text;
}

}  // namespace vireo::runtime
