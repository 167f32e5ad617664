#include <string>

#include "flightlog/bytes.h"
#include "flightlog/codec.h"

namespace vireo::flightlog {
namespace {

Record parse(Opcode op, ByteReader& r) {
  switch (op) {
    case Opcode::kHeader: {
      Header h;
      r.string(h.profile, "profile");
      r.string(h.library, "library");
      return h;
    }
    case Opcode::kFooter: {
      Footer f;
      r.u64(f.summary_start, "summary_start");
      r.u64(f.summary_offset_start, "summary_offset_start");
      r.u32(f.summary_crc, "summary_crc");
      return f;
    }
    case Opcode::kSchema: {
      Schema s;
      r.u16(s.id, "id");
      r.string(s.name, "name");
      r.string(s.encoding, "encoding");
      r.bytes_u32(s.data, "data");
      return s;
    }
    case Opcode::kChannel: {
      Channel c;
      r.u16(c.id, "id");
      r.u16(c.schema_id, "schema_id");
      r.string(c.topic, "topic");
      r.string(c.message_encoding, "message_encoding");
      r.string_map(c.metadata, "metadata");
      return c;
    }
    case Opcode::kMessage: {
      Message m;
      r.u16(m.channel_id, "channel_id");
      r.u32(m.sequence, "sequence");
      r.u64(m.log_time_ns, "log_time");
      r.u64(m.publish_time_ns, "publish_time");
      r.rest(m.data);
      return m;
    }
    case Opcode::kChunk: {
      Chunk c;
      r.u64(c.message_start_time_ns, "message_start_time");
      r.u64(c.message_end_time_ns, "message_end_time");
      r.u64(c.uncompressed_size, "uncompressed_size");
      r.u32(c.uncompressed_crc, "uncompressed_crc");
      r.string(c.compression, "compression");
      r.bytes_u64(c.records, "compressed size");
      return c;
    }
    case Opcode::kMessageIndex: {
      MessageIndex m;
      r.u16(m.channel_id, "channel_id");
      r.time_offset_array(m.log_time_ns_and_offset, "records");
      return m;
    }
    case Opcode::kChunkIndex: {
      ChunkIndex c;
      r.u64(c.message_start_time_ns, "message_start_time");
      r.u64(c.message_end_time_ns, "message_end_time");
      r.u64(c.chunk_start_offset, "chunk_start_offset");
      r.u64(c.chunk_length, "chunk_length");
      r.u16_u64_map(c.message_index_offsets, "message_index_offsets");
      r.u64(c.message_index_length, "message_index_length");
      r.string(c.compression, "compression");
      r.u64(c.compressed_size, "compressed_size");
      r.u64(c.uncompressed_size, "uncompressed_size");
      return c;
    }
    case Opcode::kAttachment: {
      Attachment a;
      r.u64(a.log_time_ns, "log_time");
      r.u64(a.create_time_ns, "create_time");
      r.string(a.name, "name");
      r.string(a.media_type, "media_type");
      r.bytes_u64(a.data, "data");
      r.u32(a.crc, "crc");
      return a;
    }
    case Opcode::kAttachmentIndex: {
      AttachmentIndex a;
      r.u64(a.offset, "offset");
      r.u64(a.length, "length");
      r.u64(a.log_time_ns, "log_time");
      r.u64(a.create_time_ns, "create_time");
      r.u64(a.data_size, "data_size");
      r.string(a.name, "name");
      r.string(a.media_type, "media_type");
      return a;
    }
    case Opcode::kStatistics: {
      Statistics s;
      r.u64(s.message_count, "message_count");
      r.u16(s.schema_count, "schema_count");
      r.u32(s.channel_count, "channel_count");
      r.u32(s.attachment_count, "attachment_count");
      r.u32(s.metadata_count, "metadata_count");
      r.u32(s.chunk_count, "chunk_count");
      r.u64(s.message_start_time_ns, "message_start_time");
      r.u64(s.message_end_time_ns, "message_end_time");
      r.u16_u64_map(s.channel_message_counts, "channel_message_counts");
      return s;
    }
    case Opcode::kMetadata: {
      Metadata m;
      r.string(m.name, "name");
      r.string_map(m.metadata, "metadata");
      return m;
    }
    case Opcode::kMetadataIndex: {
      MetadataIndex m;
      r.u64(m.offset, "offset");
      r.u64(m.length, "length");
      r.string(m.name, "name");
      return m;
    }
    case Opcode::kSummaryOffset: {
      SummaryOffset s;
      r.u8(s.group_opcode, "group_opcode");
      r.u64(s.group_start, "group_start");
      r.u64(s.group_length, "group_length");
      return s;
    }
    case Opcode::kDataEnd: {
      DataEnd d;
      r.u32(d.data_section_crc, "data_section_crc");
      return d;
    }
  }
  return DataEnd{};  // unreachable: parse_record checks the opcode first
}

// The attachment CRC covers every field before it, so it is checked on the raw content.
std::optional<Error> check_attachment_crc(const Attachment& a, std::span<const uint8_t> content) {
  if (a.crc == 0) return std::nullopt;
  const size_t covered = 8 + 8 + 4 + a.name.size() + 4 + a.media_type.size() + 8 + a.data.size();
  const uint32_t crc = crc32_of(content.first(covered));
  if (crc == a.crc) return std::nullopt;
  return Error{"Attachment record: crc " + std::to_string(a.crc) + " does not match the data (" +
               std::to_string(crc) + ")"};
}

}  // namespace

std::string opcode_name(uint8_t opcode) {
  static const char* const kNames[] = {
      "Header",     "Footer",       "Schema",        "Channel",       "Message",
      "Chunk",      "MessageIndex", "ChunkIndex",    "Attachment",    "AttachmentIndex",
      "Statistics", "Metadata",     "MetadataIndex", "SummaryOffset", "DataEnd"};
  if (opcode >= 0x01 && opcode <= 0x0F) return kNames[opcode - 1];
  static const char* const kHex = "0123456789abcdef";
  return std::string("unknown (0x") + kHex[opcode >> 4] + kHex[opcode & 15] + ")";
}

Result<std::optional<Record>> parse_record(uint8_t opcode, std::span<const uint8_t> content) {
  if (opcode < 0x01 || opcode > 0x0F) return std::optional<Record>{};
  ByteReader r(content);
  Record record = parse(static_cast<Opcode>(opcode), r);
  if (r.failed()) return Error{opcode_name(opcode) + " record: " + r.failure()};
  if (const auto* a = std::get_if<Attachment>(&record)) {
    if (auto error = check_attachment_crc(*a, content)) return *error;
  }
  return std::optional<Record>(std::move(record));
}

}  // namespace vireo::flightlog
