#include <map>
#include <stdexcept>
#include <string>

#include "flightlog/record_json.h"

namespace vireo::flightlog::testing {
namespace {

using nlohmann::json;

// The fields of one suite record by name.
class Fields {
 public:
  explicit Fields(const json& record) {
    for (const json& f : record["fields"]) values_[f[0].get<std::string>()] = f[1];
  }
  uint64_t num(const char* name) const { return std::stoull(at(name).get<std::string>()); }
  std::string str(const char* name) const { return at(name).get<std::string>(); }
  Bytes bytes(const char* name) const {
    Bytes out;
    for (const json& b : at(name))
      out.push_back(static_cast<uint8_t>(std::stoul(b.get<std::string>())));
    return out;
  }
  StringMap string_map(const char* name) const {
    StringMap out;
    for (const auto& [key, value] : at(name).items()) out[key] = value.get<std::string>();
    return out;
  }
  std::map<uint16_t, uint64_t> id_map(const char* name) const {
    std::map<uint16_t, uint64_t> out;
    for (const auto& [key, value] : at(name).items()) {
      out[static_cast<uint16_t>(std::stoul(key))] = std::stoull(value.get<std::string>());
    }
    return out;
  }

 private:
  const json& at(const char* name) const { return values_.at(name); }
  std::map<std::string, json> values_;
};

template <class T>
T narrow(uint64_t v) {
  return static_cast<T>(v);
}

Record statistics(const Fields& f) {
  Statistics s;
  s.message_count = f.num("message_count");
  s.schema_count = narrow<uint16_t>(f.num("schema_count"));
  s.channel_count = narrow<uint32_t>(f.num("channel_count"));
  s.attachment_count = narrow<uint32_t>(f.num("attachment_count"));
  s.metadata_count = narrow<uint32_t>(f.num("metadata_count"));
  s.chunk_count = narrow<uint32_t>(f.num("chunk_count"));
  s.message_start_time_ns = f.num("message_start_time");
  s.message_end_time_ns = f.num("message_end_time");
  s.channel_message_counts = f.id_map("channel_message_counts");
  return s;
}

Record chunk_index(const Fields& f) {
  ChunkIndex c;
  c.message_start_time_ns = f.num("message_start_time");
  c.message_end_time_ns = f.num("message_end_time");
  c.chunk_start_offset = f.num("chunk_start_offset");
  c.chunk_length = f.num("chunk_length");
  c.message_index_offsets = f.id_map("message_index_offsets");
  c.message_index_length = f.num("message_index_length");
  c.compression = f.str("compression");
  c.compressed_size = f.num("compressed_size");
  c.uncompressed_size = f.num("uncompressed_size");
  return c;
}

}  // namespace

Record record_from_json(const json& record) {
  const std::string type = record["type"];
  const Fields f(record);
  if (type == "Header") return Header{f.str("profile"), f.str("library")};
  if (type == "Footer") {
    return Footer{f.num("summary_start"), f.num("summary_offset_start"),
                  narrow<uint32_t>(f.num("summary_crc"))};
  }
  if (type == "Schema") {
    return Schema{narrow<uint16_t>(f.num("id")), f.str("name"), f.str("encoding"), f.bytes("data")};
  }
  if (type == "Channel") {
    return Channel{narrow<uint16_t>(f.num("id")), narrow<uint16_t>(f.num("schema_id")),
                   f.str("topic"), f.str("message_encoding"), f.string_map("metadata")};
  }
  if (type == "Message") {
    return Message{narrow<uint16_t>(f.num("channel_id")), narrow<uint32_t>(f.num("sequence")),
                   f.num("log_time"), f.num("publish_time"), f.bytes("data")};
  }
  if (type == "ChunkIndex") return chunk_index(f);
  if (type == "Attachment") {
    return Attachment{f.num("log_time"),   f.num("create_time"), f.str("name"),
                      f.str("media_type"), f.bytes("data"),      0};
  }
  if (type == "AttachmentIndex") {
    return AttachmentIndex{f.num("offset"),      f.num("length"),    f.num("log_time"),
                           f.num("create_time"), f.num("data_size"), f.str("name"),
                           f.str("media_type")};
  }
  if (type == "Statistics") return statistics(f);
  if (type == "Metadata") return Metadata{f.str("name"), f.string_map("metadata")};
  if (type == "MetadataIndex") {
    return MetadataIndex{f.num("offset"), f.num("length"), f.str("name")};
  }
  if (type == "SummaryOffset") {
    return SummaryOffset{narrow<uint8_t>(f.num("group_opcode")), f.num("group_start"),
                         f.num("group_length")};
  }
  if (type == "DataEnd") return DataEnd{narrow<uint32_t>(f.num("data_section_crc"))};
  throw std::invalid_argument("record_from_json: no such suite record type " + type);
}

}  // namespace vireo::flightlog::testing
