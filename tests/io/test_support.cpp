#include "io/test_support.h"

#include <unistd.h>

#include <opencv2/core.hpp>

#include <random>
#include <stdexcept>
#include <vector>

#include "io/jpeg.h"
#include "io/png.h"

namespace vireo::io::test {

TempDir::TempDir(const std::string& tag) {
  std::random_device rd;
  path_ = fs::temp_directory_path() /
          ("vireo-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::uint64_t hash_file(const fs::path& p) {
  const std::string bytes = read_file(p);
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::map<std::string, std::uint64_t> hash_tree(const fs::path& dir) {
  std::map<std::string, std::uint64_t> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = hash_file(e.path());
  }
  return out;
}

namespace {

std::uint32_t crc32(const std::string& bytes, std::size_t from, std::size_t to) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = from; i < to; ++i) {
    c ^= static_cast<unsigned char>(bytes[i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

void put_be(std::string& bytes, std::size_t at, std::uint32_t v, int n) {
  for (int i = 0; i < n; ++i) bytes[at + i] = static_cast<char>(v >> (8 * (n - 1 - i)));
}

}  // namespace

void write_png_claiming(const fs::path& p, std::uint32_t width_px, std::uint32_t height_px) {
  const std::string failed = write_png(p, cv::Mat(24, 32, CV_8UC1, cv::Scalar(7)));
  if (!failed.empty()) throw std::runtime_error(failed);
  std::string bytes = read_file(p);
  // 8-byte signature, then IHDR: length (4), "IHDR" (4), width (4), height (4), 5 more bytes,
  // and the CRC of type and data.
  if (bytes.compare(12, 4, "IHDR") != 0) throw std::runtime_error("no IHDR first");
  put_be(bytes, 16, width_px, 4);
  put_be(bytes, 20, height_px, 4);
  put_be(bytes, 29, crc32(bytes, 12, 29), 4);
  write_file(p, bytes);
}

void write_jpeg_claiming(const fs::path& p, std::uint16_t width_px, std::uint16_t height_px) {
  std::vector<std::uint8_t> jpeg;
  const std::string failed = encode_jpeg(cv::Mat(24, 32, CV_8UC3, cv::Scalar(1, 2, 3)), 90, jpeg);
  if (!failed.empty()) throw std::runtime_error(failed);
  std::string bytes(jpeg.begin(), jpeg.end());
  // SOF0: FF C0, length (2), precision (1), height (2), width (2).
  const std::size_t sof = bytes.find("\xff\xc0");
  if (sof == std::string::npos) throw std::runtime_error("no SOF0");
  put_be(bytes, sof + 5, height_px, 2);
  put_be(bytes, sof + 7, width_px, 2);
  write_file(p, bytes);
}

}  // namespace vireo::io::test
