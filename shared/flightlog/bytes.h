/// @file
/// Little-endian field reading with every length bounded by the bytes that remain, and the
/// matching writer. The reader remembers the first field that did not fit instead of throwing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace vireo::flightlog {

class ByteReader {
 public:
  explicit ByteReader(std::span<const uint8_t> data) : data_(data) {}

  size_t position() const { return pos_; }
  size_t remaining() const { return data_.size() - pos_; }
  /// Empty while every field fitted; else "<field>: needs N bytes, M remain".
  const std::string& failure() const { return failure_; }
  bool failed() const { return !failure_.empty(); }

  void u8(uint8_t& out, const char* field);
  void u16(uint16_t& out, const char* field);
  void u32(uint32_t& out, const char* field);
  void u64(uint64_t& out, const char* field);
  void string(std::string& out, const char* field);
  void bytes_u32(std::vector<uint8_t>& out, const char* field);
  void bytes_u64(std::vector<uint8_t>& out, const char* field);
  /// The rest of the input (Message data).
  void rest(std::vector<uint8_t>& out);
  void string_map(std::map<std::string, std::string>& out, const char* field);
  void u16_u64_map(std::map<uint16_t, uint64_t>& out, const char* field);
  void time_offset_array(std::vector<std::pair<uint64_t, uint64_t>>& out, const char* field);

 private:
  bool take(size_t n, const char* field, const uint8_t*& at);
  uint64_t little_endian(const uint8_t* at, int n) const;
  bool length_u32(const char* field, size_t& n);

  std::span<const uint8_t> data_;
  size_t pos_ = 0;
  std::string failure_;
};

class ByteWriter {
 public:
  void u8(uint8_t v) { bytes_.push_back(v); }
  void u16(uint16_t v) { little_endian(v, 2); }
  void u32(uint32_t v) { little_endian(v, 4); }
  void u64(uint64_t v) { little_endian(v, 8); }
  void raw(std::span<const uint8_t> v) { bytes_.insert(bytes_.end(), v.begin(), v.end()); }
  void string(const std::string& v);
  void bytes_u32(std::span<const uint8_t> v);
  void bytes_u64(std::span<const uint8_t> v);
  void string_map(const std::map<std::string, std::string>& v);
  void u16_u64_map(const std::map<uint16_t, uint64_t>& v);
  void time_offset_array(const std::vector<std::pair<uint64_t, uint64_t>>& v);

  std::vector<uint8_t>& bytes() { return bytes_; }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  void little_endian(uint64_t v, int n);
  std::vector<uint8_t> bytes_;
};

/// zlib's CRC-32 (the one MCAP uses), continuing from `crc` (0 to start).
uint32_t crc32_of(std::span<const uint8_t> data, uint32_t crc = 0);

}  // namespace vireo::flightlog
