/// @file
/// The bytes of a thumbnail_jpeg transfer: the encoded ThumbnailInfo, then the JPEG itself
/// (ThumbnailInfo::jpeg_bytes of it). The JPEG travels outside the codec's u16-length byte
/// fields because a full-resolution frame can exceed 64 KiB; the transfer (chunked, ≤ 4 MiB)
/// carries it whole.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "base/result.h"
#include "protocol/schema.h"

namespace vireo::protocol {

struct Thumbnail {
  ThumbnailInfo info;
  std::vector<std::uint8_t> jpeg;
};

/// Sets info.jpeg_bytes from `jpeg` and returns the transfer's bytes.
std::vector<std::uint8_t> encode_thumbnail(ThumbnailInfo info, std::span<const std::uint8_t> jpeg);

/// The thumbnail in a transfer, or why it is not one ("thumbnail: jpeg_bytes 5000 but 4000
/// follow").
base::Result<Thumbnail, std::string> decode_thumbnail(std::span<const std::uint8_t> bytes);

}  // namespace vireo::protocol
