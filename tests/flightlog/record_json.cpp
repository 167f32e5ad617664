#include "flightlog/record_json.h"

#include <string>
#include <utility>
#include <vector>

namespace vireo::flightlog::testing {
namespace {

using nlohmann::json;
using Fields = std::vector<std::pair<std::string, json>>;

json num(uint64_t v) {
  return std::to_string(v);
}

json bytes(const Bytes& data) {
  json out = json::array();
  for (uint8_t b : data) out.push_back(std::to_string(b));
  return out;
}

json string_map(const StringMap& m) {
  json out = json::object();
  for (const auto& [key, value] : m) out[key] = value;
  return out;
}

json id_map(const std::map<uint16_t, uint64_t>& m) {
  json out = json::object();
  for (const auto& [key, value] : m) out[std::to_string(key)] = num(value);
  return out;
}

Fields fields(const Header& r) {
  return {{"library", r.library}, {"profile", r.profile}};
}
Fields fields(const Footer& r) {
  return {{"summary_crc", num(r.summary_crc)},
          {"summary_offset_start", num(r.summary_offset_start)},
          {"summary_start", num(r.summary_start)}};
}
Fields fields(const Schema& r) {
  return {{"data", bytes(r.data)}, {"encoding", r.encoding}, {"id", num(r.id)}, {"name", r.name}};
}
Fields fields(const Channel& r) {
  return {{"id", num(r.id)},
          {"message_encoding", r.message_encoding},
          {"metadata", string_map(r.metadata)},
          {"schema_id", num(r.schema_id)},
          {"topic", r.topic}};
}
Fields fields(const Message& r) {
  return {{"channel_id", num(r.channel_id)},
          {"data", bytes(r.data)},
          {"log_time", num(r.log_time_ns)},
          {"publish_time", num(r.publish_time_ns)},
          {"sequence", num(r.sequence)}};
}
Fields fields(const Chunk& r) {
  return {{"compression", r.compression},
          {"message_end_time", num(r.message_end_time_ns)},
          {"message_start_time", num(r.message_start_time_ns)},
          {"uncompressed_crc", num(r.uncompressed_crc)},
          {"uncompressed_size", num(r.uncompressed_size)}};
}
Fields fields(const MessageIndex& r) {
  json records = json::array();
  for (const auto& [time_ns, offset] : r.log_time_ns_and_offset) {
    records.push_back(json::array({num(time_ns), num(offset)}));
  }
  return {{"channel_id", num(r.channel_id)}, {"records", records}};
}
Fields fields(const ChunkIndex& r) {
  return {{"chunk_length", num(r.chunk_length)},
          {"chunk_start_offset", num(r.chunk_start_offset)},
          {"compressed_size", num(r.compressed_size)},
          {"compression", r.compression},
          {"message_end_time", num(r.message_end_time_ns)},
          {"message_index_length", num(r.message_index_length)},
          {"message_index_offsets", id_map(r.message_index_offsets)},
          {"message_start_time", num(r.message_start_time_ns)},
          {"uncompressed_size", num(r.uncompressed_size)}};
}
Fields fields(const Attachment& r) {  // the suite does not list the crc
  return {{"create_time", num(r.create_time_ns)},
          {"data", bytes(r.data)},
          {"log_time", num(r.log_time_ns)},
          {"media_type", r.media_type},
          {"name", r.name}};
}
Fields fields(const AttachmentIndex& r) {
  return {{"create_time", num(r.create_time_ns)},
          {"data_size", num(r.data_size)},
          {"length", num(r.length)},
          {"log_time", num(r.log_time_ns)},
          {"media_type", r.media_type},
          {"name", r.name},
          {"offset", num(r.offset)}};
}
Fields fields(const Statistics& r) {
  return {{"attachment_count", num(r.attachment_count)},
          {"channel_count", num(r.channel_count)},
          {"channel_message_counts", id_map(r.channel_message_counts)},
          {"chunk_count", num(r.chunk_count)},
          {"message_count", num(r.message_count)},
          {"message_end_time", num(r.message_end_time_ns)},
          {"message_start_time", num(r.message_start_time_ns)},
          {"metadata_count", num(r.metadata_count)},
          {"schema_count", num(r.schema_count)}};
}
Fields fields(const Metadata& r) {
  return {{"metadata", string_map(r.metadata)}, {"name", r.name}};
}
Fields fields(const MetadataIndex& r) {
  return {{"length", num(r.length)}, {"name", r.name}, {"offset", num(r.offset)}};
}
Fields fields(const SummaryOffset& r) {
  return {{"group_length", num(r.group_length)},
          {"group_opcode", num(r.group_opcode)},
          {"group_start", num(r.group_start)}};
}
Fields fields(const DataEnd& r) {
  return {{"data_section_crc", num(r.data_section_crc)}};
}

}  // namespace

json record_json(const Record& record) {
  json out_fields = json::array();
  std::visit(
      [&](const auto& r) {
        for (auto& [name, value] : fields(r)) out_fields.push_back(json::array({name, value}));
      },
      record);
  return {{"type", opcode_name(static_cast<uint8_t>(record.index() + 1))}, {"fields", out_fields}};
}

}  // namespace vireo::flightlog::testing
