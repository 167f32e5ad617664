/// @file
/// Reading an MCAP file from its first byte to its last, chunks decompressed in place. Works on
/// files cut short (a recorder that lost power): everything up to the last complete record.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "flightlog/records.h"
#include "flightlog/result.h"

namespace vireo::flightlog {

struct StreamedFile {
  /// File order; a chunk's records stand in place of the Chunk record, which is not listed.
  /// Records with unknown opcodes are skipped.
  std::vector<Record> records;
  /// Bytes read through the end of the last complete top-level record (or the trailing magic).
  uint64_t complete_bytes = 0;
  /// Why reading stopped before the trailing magic; nullopt for a whole, valid file.
  std::optional<Error> error;
};

/// Never throws; on bad input the records read so far come back with the error.
StreamedFile read_streamed(std::span<const uint8_t> file);

}  // namespace vireo::flightlog
