#include "flightlog/bytes.h"

#include <zlib.h>

namespace vireo::flightlog {

bool ByteReader::take(size_t n, const char* field, const uint8_t*& at) {
  if (failed()) return false;
  if (n > remaining()) {
    failure_ = std::string(field) + ": needs " + std::to_string(n) + " bytes, " +
               std::to_string(remaining()) + " remain";
    return false;
  }
  at = data_.data() + pos_;
  pos_ += n;
  return true;
}

uint64_t ByteReader::little_endian(const uint8_t* at, int n) const {
  uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | at[i];
  return v;
}

void ByteReader::u8(uint8_t& out, const char* field) {
  const uint8_t* at = nullptr;
  if (take(1, field, at)) out = at[0];
}
void ByteReader::u16(uint16_t& out, const char* field) {
  const uint8_t* at = nullptr;
  if (take(2, field, at)) out = static_cast<uint16_t>(little_endian(at, 2));
}
void ByteReader::u32(uint32_t& out, const char* field) {
  const uint8_t* at = nullptr;
  if (take(4, field, at)) out = static_cast<uint32_t>(little_endian(at, 4));
}
void ByteReader::u64(uint64_t& out, const char* field) {
  const uint8_t* at = nullptr;
  if (take(8, field, at)) out = little_endian(at, 8);
}

bool ByteReader::length_u32(const char* field, size_t& n) {
  uint32_t length = 0;
  u32(length, field);
  n = length;
  return !failed();
}

void ByteReader::string(std::string& out, const char* field) {
  size_t n = 0;
  const uint8_t* at = nullptr;
  if (length_u32(field, n) && take(n, field, at)) out.assign(at, at + n);
}

void ByteReader::bytes_u32(std::vector<uint8_t>& out, const char* field) {
  size_t n = 0;
  const uint8_t* at = nullptr;
  if (length_u32(field, n) && take(n, field, at)) out.assign(at, at + n);
}

void ByteReader::bytes_u64(std::vector<uint8_t>& out, const char* field) {
  uint64_t n = 0;
  const uint8_t* at = nullptr;
  u64(n, field);
  if (failed()) return;
  // Compare before narrowing: a 64-bit length must never wrap into a small allocation.
  if (n > remaining()) {
    failure_ = std::string(field) + " " + std::to_string(n) + " runs past the end of the record (" +
               std::to_string(remaining()) + " bytes remain)";
    return;
  }
  if (take(static_cast<size_t>(n), field, at)) out.assign(at, at + n);
}

void ByteReader::rest(std::vector<uint8_t>& out) {
  if (failed()) return;
  out.assign(data_.begin() + static_cast<std::ptrdiff_t>(pos_), data_.end());
  pos_ = data_.size();
}

void ByteReader::string_map(std::map<std::string, std::string>& out, const char* field) {
  size_t n = 0;
  const uint8_t* at = nullptr;
  if (!length_u32(field, n) || !take(n, field, at)) return;
  ByteReader entries({at, n});
  while (entries.remaining() > 0 && !entries.failed()) {
    std::string key, value;
    entries.string(key, field);
    entries.string(value, field);
    if (!entries.failed()) out[key] = value;
  }
  if (entries.failed()) failure_ = entries.failure();
}

void ByteReader::u16_u64_map(std::map<uint16_t, uint64_t>& out, const char* field) {
  size_t n = 0;
  const uint8_t* at = nullptr;
  if (!length_u32(field, n) || !take(n, field, at)) return;
  ByteReader entries({at, n});
  while (entries.remaining() > 0 && !entries.failed()) {
    uint16_t key = 0;
    uint64_t value = 0;
    entries.u16(key, field);
    entries.u64(value, field);
    if (!entries.failed()) out[key] = value;
  }
  if (entries.failed()) failure_ = entries.failure();
}

void ByteReader::time_offset_array(std::vector<std::pair<uint64_t, uint64_t>>& out,
                                   const char* field) {
  size_t n = 0;
  const uint8_t* at = nullptr;
  if (!length_u32(field, n) || !take(n, field, at)) return;
  ByteReader entries({at, n});
  while (entries.remaining() > 0 && !entries.failed()) {
    uint64_t time_ns = 0, offset = 0;
    entries.u64(time_ns, field);
    entries.u64(offset, field);
    if (!entries.failed()) out.emplace_back(time_ns, offset);
  }
  if (entries.failed()) failure_ = entries.failure();
}

void ByteWriter::little_endian(uint64_t v, int n) {
  for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

void ByteWriter::string(const std::string& v) {
  u32(static_cast<uint32_t>(v.size()));
  bytes_.insert(bytes_.end(), v.begin(), v.end());
}

void ByteWriter::bytes_u32(std::span<const uint8_t> v) {
  u32(static_cast<uint32_t>(v.size()));
  raw(v);
}

void ByteWriter::bytes_u64(std::span<const uint8_t> v) {
  u64(v.size());
  raw(v);
}

void ByteWriter::string_map(const std::map<std::string, std::string>& v) {
  ByteWriter entries;
  for (const auto& [key, value] : v) {
    entries.string(key);
    entries.string(value);
  }
  bytes_u32(entries.bytes());
}

void ByteWriter::u16_u64_map(const std::map<uint16_t, uint64_t>& v) {
  ByteWriter entries;
  for (const auto& [key, value] : v) {
    entries.u16(key);
    entries.u64(value);
  }
  bytes_u32(entries.bytes());
}

void ByteWriter::time_offset_array(const std::vector<std::pair<uint64_t, uint64_t>>& v) {
  ByteWriter entries;
  for (const auto& [time_ns, offset] : v) {
    entries.u64(time_ns);
    entries.u64(offset);
  }
  bytes_u32(entries.bytes());
}

uint32_t crc32_of(std::span<const uint8_t> data, uint32_t crc) {
  // zlib takes uInt lengths: feed large spans in pieces.
  while (!data.empty()) {
    const size_t n = std::min<size_t>(data.size(), 1u << 30);
    crc = static_cast<uint32_t>(::crc32(crc, data.data(), static_cast<uInt>(n)));
    data = data.subspan(n);
  }
  return crc;
}

}  // namespace vireo::flightlog
