/// @file
/// Writing an MCAP file: messages into zstd chunks, a MessageIndex after each chunk, and a
/// summary (schemas, channels, statistics, chunk/attachment/metadata indexes, summary
/// offsets) so that indexed readers seek instead of scanning. Bytes go to a sink as they are
/// final, so a crash loses at most the open chunk; a streamed reader reads the rest.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "flightlog/records.h"

namespace vireo::flightlog {

struct WriterOptions {
  std::string profile;
  std::string library = "vireo flightlog";
  /// A chunk is closed once its uncompressed records reach this many bytes...
  uint64_t chunk_size_bytes = 1 << 20;
  /// ...or once a message's log time is this far past the chunk's first message.
  uint64_t chunk_duration_ns = 500'000'000;
  bool compress = true;  // "zstd"; false: stored chunks ("")
  int zstd_level = 3;
};

/// Receives the file's bytes in order.
using ByteSink = std::function<void(std::span<const uint8_t>)>;

class Writer {
 public:
  Writer(ByteSink sink, WriterOptions options);

  /// The new schema's id (1, 2, ...).
  uint16_t add_schema(const std::string& name, const std::string& encoding, const Bytes& data);
  /// The new channel's id (1, 2, ...); schema_id 0 for none. Its messages go into the chunks of
  /// `chunk_group`: each group has its open chunk, closed by the rules above on its own, so a
  /// bulky channel (images) in a group of its own leaves the telemetry's chunks small and a
  /// reader of one channel decompresses only its group's chunks. Chunks of different groups
  /// overlap in time (MCAP allows it; the chunk indexes say which channels each holds).
  uint16_t add_channel(const std::string& topic, const std::string& message_encoding,
                       uint16_t schema_id, const StringMap& metadata = {}, uint8_t chunk_group = 0);
  void write_message(const Message& message);
  void write_attachment(const Attachment& attachment);
  void write_metadata(const Metadata& metadata);

  /// Closes each open chunk whose first message was logged at least chunk_duration_ns before
  /// `now_ns`: the caller's bound on how long data stays unwritten.
  void close_chunk_if_older_than(uint64_t now_ns);
  /// Closes every open chunk now (those that hold anything), in group order.
  void close_chunk();
  /// DataEnd, the summary, the footer and the trailing magic. Nothing may be written after.
  void finish();

  uint64_t bytes_written() const { return offset_; }

 private:
  struct OpenChunk {
    Bytes records;
    uint64_t start_ns = 0, end_ns = 0;
    bool has_messages = false;
    std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> index;
  };

  void put(const Record& record);
  void emit_bytes(std::span<const uint8_t> bytes);
  void close_chunk(OpenChunk& chunk);
  void write_message_indexes(OpenChunk& chunk, ChunkIndex& index);
  /// The summary and summary offset sections; offsets_start: where the latter begins.
  Bytes summary_section(uint64_t summary_start, uint64_t& offsets_start);

  ByteSink sink_;
  WriterOptions options_;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  bool finished_ = false;
  std::map<uint8_t, OpenChunk> chunks_;  ///< by chunk group
  std::map<uint16_t, uint8_t> group_of_channel_;
  /// Schemas already in each group's chunks (a channel's schema precedes it in its group, so a
  /// streamed reader knows it whichever group's chunk comes first).
  std::map<uint8_t, std::vector<uint16_t>> schemas_in_group_;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  Statistics statistics_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<AttachmentIndex> attachment_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
};

/// A sink appending to `out` (which must outlive the writer).
ByteSink vector_sink(Bytes& out);

}  // namespace vireo::flightlog
