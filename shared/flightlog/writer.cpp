#include "flightlog/writer.h"

#include <algorithm>

#include "flightlog/bytes.h"
#include "flightlog/chunk.h"
#include "flightlog/codec.h"

namespace vireo::flightlog {

ByteSink vector_sink(Bytes& out) {
  return
      [&out](std::span<const uint8_t> bytes) { out.insert(out.end(), bytes.begin(), bytes.end()); };
}

Writer::Writer(ByteSink sink, WriterOptions options)
    : sink_(std::move(sink)), options_(std::move(options)) {
  emit_bytes(kMagic);
  put(Header{options_.profile, options_.library});
}

void Writer::emit_bytes(std::span<const uint8_t> bytes) {
  data_crc_ = crc32_of(bytes, data_crc_);
  offset_ += bytes.size();
  sink_(bytes);
}

void Writer::put(const Record& record) {
  Bytes framed;
  append_record(record, framed);
  emit_bytes(framed);
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                            const Bytes& data) {
  schemas_.push_back(Schema{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data});
  return schemas_.back().id;
}

uint16_t Writer::add_channel(const std::string& topic, const std::string& message_encoding,
                             uint16_t schema_id, const StringMap& metadata, uint8_t chunk_group) {
  Channel channel{static_cast<uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding,
                  metadata};
  OpenChunk& chunk = chunks_[chunk_group];
  auto& written = schemas_in_group_[chunk_group];
  if (schema_id != 0 && schema_id <= schemas_.size() &&
      std::find(written.begin(), written.end(), schema_id) == written.end()) {
    append_record(schemas_[schema_id - 1], chunk.records);  // identical copies are allowed
    written.push_back(schema_id);
  }
  append_record(channel, chunk.records);
  group_of_channel_[channel.id] = chunk_group;
  channels_.push_back(std::move(channel));
  statistics_.channel_message_counts[channels_.back().id] = 0;
  return channels_.back().id;
}

void Writer::write_message(const Message& message) {
  OpenChunk& chunk = chunks_[group_of_channel_[message.channel_id]];
  if (chunk.has_messages && message.log_time_ns >= chunk.start_ns &&
      message.log_time_ns - chunk.start_ns >= options_.chunk_duration_ns) {
    close_chunk(chunk);
  }
  const uint64_t offset_in_chunk = chunk.records.size();
  append_record(message, chunk.records);
  chunk.index[message.channel_id].emplace_back(message.log_time_ns, offset_in_chunk);
  chunk.start_ns =
      chunk.has_messages ? std::min(chunk.start_ns, message.log_time_ns) : message.log_time_ns;
  chunk.end_ns = std::max(chunk.end_ns, message.log_time_ns);
  chunk.has_messages = true;

  Statistics& s = statistics_;
  s.message_start_time_ns = s.message_count == 0
                                ? message.log_time_ns
                                : std::min(s.message_start_time_ns, message.log_time_ns);
  s.message_end_time_ns = std::max(s.message_end_time_ns, message.log_time_ns);
  ++s.message_count;
  ++s.channel_message_counts[message.channel_id];
  if (chunk.records.size() >= options_.chunk_size_bytes) close_chunk(chunk);
}

void Writer::close_chunk_if_older_than(uint64_t now_ns) {
  for (auto& [group, chunk] : chunks_) {
    if (chunk.has_messages && now_ns >= chunk.start_ns &&
        now_ns - chunk.start_ns >= options_.chunk_duration_ns) {
      close_chunk(chunk);
    }
  }
}

void Writer::close_chunk() {
  for (auto& [group, chunk] : chunks_) close_chunk(chunk);
}

void Writer::close_chunk(OpenChunk& open) {
  if (open.records.empty()) return;
  Chunk chunk;
  chunk.message_start_time_ns = open.has_messages ? open.start_ns : 0;
  chunk.message_end_time_ns = open.has_messages ? open.end_ns : 0;
  chunk.uncompressed_size = open.records.size();
  chunk.uncompressed_crc = crc32_of(open.records);
  chunk.compression = options_.compress ? "zstd" : "";
  chunk.records =
      options_.compress ? zstd_compress(open.records, options_.zstd_level) : open.records;

  ChunkIndex index;
  index.message_start_time_ns = chunk.message_start_time_ns;
  index.message_end_time_ns = chunk.message_end_time_ns;
  index.chunk_start_offset = offset_;
  index.compression = chunk.compression;
  index.compressed_size = chunk.records.size();
  index.uncompressed_size = chunk.uncompressed_size;
  put(chunk);
  index.chunk_length = offset_ - index.chunk_start_offset;
  write_message_indexes(open, index);
  chunk_indexes_.push_back(std::move(index));
  ++statistics_.chunk_count;
  open = OpenChunk{};
}

void Writer::write_message_indexes(OpenChunk& chunk, ChunkIndex& index) {
  const uint64_t start = offset_;
  for (auto& [channel_id, entries] : chunk.index) {
    index.message_index_offsets[channel_id] = offset_;
    put(MessageIndex{channel_id, std::move(entries)});
  }
  index.message_index_length = offset_ - start;
}

void Writer::write_attachment(const Attachment& attachment) {
  close_chunk();  // attachments live outside chunks; closing first keeps file order
  AttachmentIndex index{offset_,
                        0,
                        attachment.log_time_ns,
                        attachment.create_time_ns,
                        attachment.data.size(),
                        attachment.name,
                        attachment.media_type};
  put(attachment);
  index.length = offset_ - index.offset;
  attachment_indexes_.push_back(std::move(index));
  ++statistics_.attachment_count;
}

void Writer::write_metadata(const Metadata& metadata) {
  close_chunk();
  MetadataIndex index{offset_, 0, metadata.name};
  put(metadata);
  index.length = offset_ - index.offset;
  metadata_indexes_.push_back(std::move(index));
  ++statistics_.metadata_count;
}

Bytes Writer::summary_section(uint64_t summary_start, uint64_t& offsets_start) {
  statistics_.schema_count = static_cast<uint16_t>(schemas_.size());
  statistics_.channel_count = static_cast<uint32_t>(channels_.size());
  Bytes summary;
  std::vector<SummaryOffset> offsets;
  auto group = [&](Opcode opcode, const auto& records) {
    if (records.empty()) return;
    const uint64_t start = summary.size();
    for (const auto& r : records) append_record(r, summary);
    offsets.push_back(
        {static_cast<uint8_t>(opcode), summary_start + start, summary.size() - start});
  };
  group(Opcode::kSchema, schemas_);
  group(Opcode::kChannel, channels_);
  group(Opcode::kStatistics, std::vector<Statistics>{statistics_});
  group(Opcode::kChunkIndex, chunk_indexes_);
  group(Opcode::kAttachmentIndex, attachment_indexes_);
  group(Opcode::kMetadataIndex, metadata_indexes_);
  offsets_start = summary_start + summary.size();
  for (const SummaryOffset& o : offsets) append_record(o, summary);
  return summary;
}

void Writer::finish() {
  if (finished_) return;
  finished_ = true;
  close_chunk();
  put(DataEnd{data_crc_});
  const uint64_t summary_start = offset_;
  uint64_t offsets_start = 0;
  Bytes summary = summary_section(summary_start, offsets_start);
  Footer footer{summary_start, offsets_start, 0};
  Bytes footer_bytes;
  append_record(footer, footer_bytes);
  // summary_crc: the summary and offset sections, then the footer up to summary_crc itself.
  uint32_t crc = crc32_of(summary);
  crc = crc32_of(std::span(footer_bytes).first(footer_bytes.size() - 4), crc);
  footer.summary_crc = crc;
  footer_bytes.clear();
  append_record(footer, footer_bytes);
  summary.insert(summary.end(), footer_bytes.begin(), footer_bytes.end());
  summary.insert(summary.end(), std::begin(kMagic), std::end(kMagic));
  emit_bytes(summary);
}

}  // namespace vireo::flightlog
