// Helpers for the io tests: temporary directories, file hashing, crafted datasets.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace vireo::io::test {

namespace fs = std::filesystem;

/// A fresh directory under the system temp dir, removed at destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  ~TempDir();
  const fs::path& path() const { return path_; }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

std::string read_file(const fs::path& p);
void write_file(const fs::path& p, const std::string& text);
/// FNV-1a 64 of a file's bytes.
std::uint64_t hash_file(const fs::path& p);
/// Relative path -> hash of every regular file under `dir`.
std::map<std::string, std::uint64_t> hash_tree(const fs::path& dir);

/// A valid 32x24 grey PNG whose header then claims `width_px` x `height_px` (its CRC fixed, so
/// libpng believes it): what a corrupt or hostile file looks like to a reader.
void write_png_claiming(const fs::path& p, std::uint32_t width_px, std::uint32_t height_px);
/// The same for a baseline JPEG (its SOF0 patched; at most 65535 a side).
void write_jpeg_claiming(const fs::path& p, std::uint16_t width_px, std::uint16_t height_px);

}  // namespace vireo::io::test
