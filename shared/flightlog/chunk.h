/// @file
/// A chunk's records field decompressed: "" (stored) and "zstd"; "lz4" and others are refused.
#pragma once

#include <cstdint>
#include <vector>

#include "flightlog/records.h"
#include "flightlog/result.h"

namespace vireo::flightlog {

/// Chunks that claim more than this are refused (no flight recording writes chunks this big).
inline constexpr uint64_t kMaxChunkUncompressedBytes = uint64_t{1} << 30;

/// The chunk's records, uncompressed_size bytes long, their CRC checked when it is not zero.
/// Errors start with "Chunk record: " and name the field.
Result<Bytes> decompress_chunk(const Chunk& chunk);

/// `records` compressed with zstd at `level`.
Bytes zstd_compress(const Bytes& records, int level);

}  // namespace vireo::flightlog
