#include "flightlog/summary_reader.h"

#include <algorithm>
#include <cstring>
#include <exception>
#include <map>
#include <string>

#include "flightlog/bytes.h"
#include "flightlog/chunk.h"
#include "flightlog/footer.h"
#include "flightlog/walk.h"

namespace vireo::flightlog {
namespace {

Result<FileSummary> summary_of(std::span<const uint8_t> file) {
  uint64_t footer_offset = 0;
  auto footer = footer_of(file, footer_offset);
  if (!footer) return footer.error();
  const uint64_t start = footer->summary_start;
  const uint64_t end =
      footer->summary_offset_start != 0 ? footer->summary_offset_start : footer_offset;
  if (start == 0) return at_offset(footer_offset, "Footer record: the file has no summary");
  if (start < sizeof(kMagic) || start > end || end > footer_offset) {
    return at_offset(footer_offset, "Footer record: summary_start " + std::to_string(start) +
                                        " does not lie before the footer");
  }
  if (auto error = check_summary_crc(file, *footer, footer_offset)) return *error;
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  FileSummary out;
  const auto summary = file.subspan(start, end - start);
  size_t pos = 0;
  while (pos < summary.size()) {
    auto framed = next_framed(summary, pos, start, "summary section");
    if (!framed) return framed.error();
    auto parsed = parse_framed(*framed);
    if (!parsed) return parsed.error();
    if (!parsed->has_value()) continue;
    Record& r = **parsed;
    if (auto* s = std::get_if<Schema>(&r); s && s->id != 0) schemas.emplace(s->id, std::move(*s));
    if (auto* c = std::get_if<Channel>(&r)) channels.emplace(c->id, std::move(*c));
    if (auto* i = std::get_if<ChunkIndex>(&r)) out.chunk_indexes.push_back(std::move(*i));
    if (auto* a = std::get_if<AttachmentIndex>(&r)) out.attachment_indexes.push_back(std::move(*a));
    if (auto* m = std::get_if<MetadataIndex>(&r)) out.metadata_indexes.push_back(std::move(*m));
    if (auto* s = std::get_if<Statistics>(&r)) out.statistics = std::move(*s);
  }
  for (auto& [id, s] : schemas) out.schemas.push_back(std::move(s));
  for (auto& [id, c] : channels) out.channels.push_back(std::move(c));
  std::stable_sort(out.chunk_indexes.begin(), out.chunk_indexes.end(),
                   [](const ChunkIndex& a, const ChunkIndex& b) {
                     return a.chunk_start_offset < b.chunk_start_offset;
                   });
  return out;
}

// The framed record at `offset`, which must lie inside the file.
Result<FramedRecord> framed_at(std::span<const uint8_t> file, uint64_t offset) {
  if (offset >= file.size()) {
    return at_offset(offset, "an index points past the end of the file (" +
                                 std::to_string(file.size()) + " bytes)");
  }
  size_t pos = static_cast<size_t>(offset);
  return next_framed(file, pos, 0, "file");
}

}  // namespace

Result<FileSummary> read_summary(std::span<const uint8_t> file) {
  try {
    return summary_of(file);
  } catch (const std::exception& e) {  // allocation failure: every length is bounded first
    return Error{std::string("out of memory reading the summary: ") + e.what()};
  }
}

Result<Bytes> read_chunk_at(std::span<const uint8_t> file, const ChunkIndex& index) {
  auto framed = framed_at(file, index.chunk_start_offset);
  if (!framed) return framed.error();
  if (framed->opcode != static_cast<uint8_t>(Opcode::kChunk)) {
    return at_offset(framed->offset, "ChunkIndex points at " + opcode_name(framed->opcode) +
                                         ", not a Chunk record");
  }
  auto parsed = parse_framed(*framed);
  if (!parsed) return parsed.error();
  auto records = decompress_chunk(std::get<Chunk>(**parsed));
  if (!records) return at_offset(framed->offset, records.error().message);
  return std::move(records.value());
}

Result<MessageIndex> read_message_index(std::span<const uint8_t> file, const ChunkIndex& index,
                                        uint16_t channel_id) {
  const auto it = index.message_index_offsets.find(channel_id);
  if (it == index.message_index_offsets.end()) return MessageIndex{channel_id, {}};
  auto framed = framed_at(file, it->second);
  if (!framed) return framed.error();
  if (framed->opcode != static_cast<uint8_t>(Opcode::kMessageIndex)) {
    return at_offset(framed->offset, "ChunkIndex points at " + opcode_name(framed->opcode) +
                                         ", not a MessageIndex record");
  }
  auto parsed = parse_framed(*framed);
  if (!parsed) return parsed.error();
  return std::get<MessageIndex>(std::move(**parsed));
}

Result<Record> read_record_at(std::span<const uint8_t> file, uint64_t offset) {
  auto framed = framed_at(file, offset);
  if (!framed) return framed.error();
  auto parsed = parse_framed(*framed);
  if (!parsed) return parsed.error();
  if (!parsed->has_value()) {
    return at_offset(offset, "unknown record " + opcode_name(framed->opcode));
  }
  return std::move(**parsed);
}

bool view_message(std::span<const uint8_t> content, MessageView& out) {
  if (content.size() < 2 + 4 + 8 + 8) return false;
  auto le = [&](size_t at, int n) {
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = v << 8 | content[at + static_cast<size_t>(i)];
    return v;
  };
  out.channel_id = static_cast<uint16_t>(le(0, 2));
  out.sequence = static_cast<uint32_t>(le(2, 4));
  out.log_time_ns = le(6, 8);
  out.data = content.subspan(22);
  return true;
}

}  // namespace vireo::flightlog
