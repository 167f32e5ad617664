#include "recorder/log_paths.h"

#include <cctype>
#include <cstdlib>
#include <ctime>
#include <system_error>

namespace vireo::recorder {

namespace fs = std::filesystem;

fs::path default_log_dir() {
  if (const char* d = std::getenv("VIREO_LOG_DIR"); d && *d) return d;
  if (const char* d = std::getenv("XDG_STATE_HOME"); d && *d) return fs::path(d) / "vireo/logs";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".local/state/vireo/logs";
  return "vireo-logs";
}

fs::path dated_log_file(const fs::path& dir, std::string_view program, std::string_view tag,
                        std::chrono::system_clock::time_point now) {
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H-%M-%SZ", &utc);
  std::string safe(tag);
  for (char& c : safe) {
    const bool plain = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.';
    if (!plain) c = '_';
  }
  const std::string stem = std::string(when) + "_" + std::string(program) + "_" + safe;
  fs::path file = dir / (stem + ".mcap");
  std::error_code ec;
  for (int n = 2; fs::exists(file, ec); ++n)
    file = dir / (stem + "-" + std::to_string(n) + ".mcap");
  return file;
}

}  // namespace vireo::recorder
