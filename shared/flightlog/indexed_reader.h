/// @file
/// Reading an MCAP file through its summary: the footer, then the summary section, then only
/// the chunks the chunk indexes point at. A file without chunk indexes (messages written
/// outside chunks, or no summary) is read by a streamed pass instead, as it has no index.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "flightlog/records.h"
#include "flightlog/result.h"

namespace vireo::flightlog {

struct IndexedFile {
  std::vector<Schema> schemas;    // each id once, by id
  std::vector<Channel> channels;  // each id once, by id
  /// By log_time_ns; messages with equal times in file order.
  std::vector<Message> messages;
  std::optional<Statistics> statistics;
  std::vector<ChunkIndex> chunk_indexes;  // by chunk_start_offset
  std::vector<AttachmentIndex> attachment_indexes;
  std::vector<MetadataIndex> metadata_indexes;
};

/// Never throws; errors name the offset, the record and the field.
Result<IndexedFile> read_indexed(std::span<const uint8_t> file);

}  // namespace vireo::flightlog
