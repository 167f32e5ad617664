/// @file
/// Reading an MCAP file's summary without its chunks, and then one chunk or one MessageIndex at a
/// time: what a tool needs to describe an hour-long log without decompressing it, or to read one
/// channel's chunks only (ChunkIndex.message_index_offsets names the channels a chunk holds).
/// read_indexed reads everything at once; these are the pieces for reading lazily.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "flightlog/records.h"
#include "flightlog/result.h"

namespace vireo::flightlog {

struct FileSummary {
  std::vector<Schema> schemas;    // each id once, by id
  std::vector<Channel> channels;  // each id once, by id
  std::optional<Statistics> statistics;
  std::vector<ChunkIndex> chunk_indexes;  // by chunk_start_offset
  std::vector<AttachmentIndex> attachment_indexes;
  std::vector<MetadataIndex> metadata_indexes;
};

/// The footer and the summary section (its CRC checked); no chunk is read. An error for a file
/// without a footer (cut short) or without a summary (summary_start 0).
Result<FileSummary> read_summary(std::span<const uint8_t> file);

/// The decompressed records of the chunk `index` points at (CRC checked).
Result<Bytes> read_chunk_at(std::span<const uint8_t> file, const ChunkIndex& index);

/// The chunk's MessageIndex for `channel_id` (log times and offsets into the chunk's records),
/// read from the file without decompressing the chunk; an empty index when it has none.
Result<MessageIndex> read_message_index(std::span<const uint8_t> file, const ChunkIndex& index,
                                        uint16_t channel_id);

/// The top-level record at `offset` (an Attachment or Metadata record an index points at).
Result<Record> read_record_at(std::span<const uint8_t> file, uint64_t offset);

/// A Message record's fields read in place, `data` pointing into `content` (no copy): the fast
/// path for scanning a chunk's messages. False when content is shorter than the fixed fields.
struct MessageView {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;
  std::span<const uint8_t> data;
};
bool view_message(std::span<const uint8_t> content, MessageView& out);

}  // namespace vireo::flightlog
