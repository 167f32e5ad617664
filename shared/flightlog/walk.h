/// @file
/// Framing shared by the readers: <opcode><u64 length><content>, every length checked against
/// what remains before anything is read or allocated.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "flightlog/codec.h"
#include "flightlog/result.h"

namespace vireo::flightlog {

struct FramedRecord {
  uint64_t offset = 0;  // of the opcode byte, in the file (or in the chunk's records)
  uint8_t opcode = 0;
  std::span<const uint8_t> content;
  uint64_t end() const { return offset + 9 + content.size(); }
};

/// The record at data[pos], pos advanced past it. `base` is added to offsets in errors.
Result<FramedRecord> next_framed(std::span<const uint8_t> data, size_t& pos, uint64_t base,
                                 const char* where);

/// "offset N: " + message.
Error at_offset(uint64_t offset, const std::string& message);

/// The framed record parsed; nullopt for unknown opcodes; errors name the offset.
Result<std::optional<Record>> parse_framed(const FramedRecord& framed);

}  // namespace vireo::flightlog
