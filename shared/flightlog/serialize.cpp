#include <type_traits>

#include "flightlog/bytes.h"
#include "flightlog/codec.h"

namespace vireo::flightlog {
namespace {

void write(const Header& h, ByteWriter& w) {
  w.string(h.profile);
  w.string(h.library);
}
void write(const Footer& f, ByteWriter& w) {
  w.u64(f.summary_start);
  w.u64(f.summary_offset_start);
  w.u32(f.summary_crc);
}
void write(const Schema& s, ByteWriter& w) {
  w.u16(s.id);
  w.string(s.name);
  w.string(s.encoding);
  w.bytes_u32(s.data);
}
void write(const Channel& c, ByteWriter& w) {
  w.u16(c.id);
  w.u16(c.schema_id);
  w.string(c.topic);
  w.string(c.message_encoding);
  w.string_map(c.metadata);
}
void write(const Message& m, ByteWriter& w) {
  w.u16(m.channel_id);
  w.u32(m.sequence);
  w.u64(m.log_time_ns);
  w.u64(m.publish_time_ns);
  w.raw(m.data);
}
void write(const Chunk& c, ByteWriter& w) {
  w.u64(c.message_start_time_ns);
  w.u64(c.message_end_time_ns);
  w.u64(c.uncompressed_size);
  w.u32(c.uncompressed_crc);
  w.string(c.compression);
  w.bytes_u64(c.records);
}
void write(const MessageIndex& m, ByteWriter& w) {
  w.u16(m.channel_id);
  w.time_offset_array(m.log_time_ns_and_offset);
}
void write(const ChunkIndex& c, ByteWriter& w) {
  w.u64(c.message_start_time_ns);
  w.u64(c.message_end_time_ns);
  w.u64(c.chunk_start_offset);
  w.u64(c.chunk_length);
  w.u16_u64_map(c.message_index_offsets);
  w.u64(c.message_index_length);
  w.string(c.compression);
  w.u64(c.compressed_size);
  w.u64(c.uncompressed_size);
}
void write(const Attachment& a, ByteWriter& w) {
  const size_t start = w.bytes().size();
  w.u64(a.log_time_ns);
  w.u64(a.create_time_ns);
  w.string(a.name);
  w.string(a.media_type);
  w.bytes_u64(a.data);
  // The CRC is always computed here: a.crc is only what a reader found.
  w.u32(crc32_of(std::span(w.bytes()).subspan(start)));
}
void write(const AttachmentIndex& a, ByteWriter& w) {
  w.u64(a.offset);
  w.u64(a.length);
  w.u64(a.log_time_ns);
  w.u64(a.create_time_ns);
  w.u64(a.data_size);
  w.string(a.name);
  w.string(a.media_type);
}
void write(const Statistics& s, ByteWriter& w) {
  w.u64(s.message_count);
  w.u16(s.schema_count);
  w.u32(s.channel_count);
  w.u32(s.attachment_count);
  w.u32(s.metadata_count);
  w.u32(s.chunk_count);
  w.u64(s.message_start_time_ns);
  w.u64(s.message_end_time_ns);
  w.u16_u64_map(s.channel_message_counts);
}
void write(const Metadata& m, ByteWriter& w) {
  w.string(m.name);
  w.string_map(m.metadata);
}
void write(const MetadataIndex& m, ByteWriter& w) {
  w.u64(m.offset);
  w.u64(m.length);
  w.string(m.name);
}
void write(const SummaryOffset& s, ByteWriter& w) {
  w.u8(s.group_opcode);
  w.u64(s.group_start);
  w.u64(s.group_length);
}
void write(const DataEnd& d, ByteWriter& w) {
  w.u32(d.data_section_crc);
}

}  // namespace

Opcode opcode_of(const Record& record) {
  // The variant's alternatives are in opcode order, starting at Header = 0x01.
  return static_cast<Opcode>(record.index() + 1);
}

void append_record(const Record& record, std::vector<uint8_t>& out) {
  ByteWriter content;
  std::visit([&](const auto& r) { write(r, content); }, record);
  ByteWriter framed;
  framed.u8(static_cast<uint8_t>(opcode_of(record)));
  framed.u64(content.bytes().size());
  out.insert(out.end(), framed.bytes().begin(), framed.bytes().end());
  out.insert(out.end(), content.bytes().begin(), content.bytes().end());
}

}  // namespace vireo::flightlog
