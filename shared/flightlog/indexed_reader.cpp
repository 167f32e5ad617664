#include "flightlog/indexed_reader.h"

#include <algorithm>
#include <cstring>
#include <exception>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "flightlog/bytes.h"
#include "flightlog/chunk.h"
#include "flightlog/footer.h"
#include "flightlog/stream_reader.h"
#include "flightlog/walk.h"

namespace vireo::flightlog {
namespace {

class IndexedReader {
 public:
  explicit IndexedReader(std::span<const uint8_t> file) : file_(file) {}

  Result<IndexedFile> run() {
    if (auto error = read_footer()) return *error;
    if (footer_.summary_start != 0) {
      if (auto error = read_summary()) return *error;
    }
    // Chunks in file order, so that messages with equal log times stay in file order.
    std::stable_sort(chunk_indexes_.begin(), chunk_indexes_.end(),
                     [](const auto& a, const auto& b) {
                       return a.first.chunk_start_offset < b.first.chunk_start_offset;
                     });
    if (chunk_indexes_.empty()) {
      if (auto error = read_unindexed()) return *error;
    }
    for (const auto& [index, record_offset] : chunk_indexes_) {
      if (auto error = read_chunk(index, record_offset)) return *error;
      out_.chunk_indexes.push_back(index);
    }
    finish();
    return std::move(out_);
  }

 private:
  std::optional<Error> read_footer() {
    auto footer = footer_of(file_, footer_offset_);
    if (!footer) return footer.error();
    footer_ = *footer;
    return std::nullopt;
  }

  std::optional<Error> read_summary() {
    const uint64_t start = footer_.summary_start;
    const uint64_t end =
        footer_.summary_offset_start != 0 ? footer_.summary_offset_start : footer_offset_;
    if (start < sizeof(kMagic) || start > end || end > footer_offset_) {
      return at_offset(footer_offset_, "Footer record: summary_start " + std::to_string(start) +
                                           " and summary_offset_start " +
                                           std::to_string(footer_.summary_offset_start) +
                                           " do not lie before the footer");
    }
    if (auto error = check_summary_crc(file_, footer_, footer_offset_)) return error;
    const auto summary = file_.subspan(start, end - start);
    size_t pos = 0;
    while (pos < summary.size()) {
      auto framed = next_framed(summary, pos, start, "summary section");
      if (!framed) return framed.error();
      auto parsed = parse_framed(*framed);
      if (!parsed) return parsed.error();
      if (parsed->has_value()) take_summary_record(std::move(**parsed), framed->offset);
    }
    return std::nullopt;
  }

  void take_summary_record(Record&& record, uint64_t offset) {
    if (auto* s = std::get_if<Schema>(&record)) take_schema(std::move(*s));
    if (auto* c = std::get_if<Channel>(&record)) channels_.emplace(c->id, std::move(*c));
    if (auto* i = std::get_if<ChunkIndex>(&record))
      chunk_indexes_.emplace_back(std::move(*i), offset);
    if (auto* a = std::get_if<AttachmentIndex>(&record)) {
      out_.attachment_indexes.push_back(std::move(*a));
    }
    if (auto* m = std::get_if<MetadataIndex>(&record)) {
      out_.metadata_indexes.push_back(std::move(*m));
    }
    if (auto* s = std::get_if<Statistics>(&record)) out_.statistics = std::move(*s);
  }

  void take_schema(Schema&& schema) {
    if (schema.id != 0) schemas_.emplace(schema.id, std::move(schema));  // id 0 is invalid
  }

  // Schemas, channels and messages wherever they are, chunks included.
  void take_data_record(Record&& record) {
    if (auto* s = std::get_if<Schema>(&record)) take_schema(std::move(*s));
    if (auto* c = std::get_if<Channel>(&record)) channels_.emplace(c->id, std::move(*c));
    if (auto* m = std::get_if<Message>(&record)) out_.messages.push_back(std::move(*m));
  }

  std::optional<Error> read_unindexed() {
    StreamedFile streamed = read_streamed(file_);
    if (streamed.error) return streamed.error;
    for (Record& record : streamed.records) take_data_record(std::move(record));
    return std::nullopt;
  }

  std::optional<Error> read_chunk(const ChunkIndex& index, uint64_t record_offset) {
    const std::string where =
        "ChunkIndex record for the chunk at " + std::to_string(index.chunk_start_offset) + ": ";
    if (index.chunk_start_offset >= footer_offset_ ||
        index.chunk_length > footer_offset_ - index.chunk_start_offset) {
      return at_offset(record_offset, where + "chunk_length " + std::to_string(index.chunk_length) +
                                          " runs past the data section");
    }
    size_t pos = static_cast<size_t>(index.chunk_start_offset);
    auto framed = next_framed(file_, pos, 0, "file");
    if (!framed) return framed.error();
    if (framed->opcode != static_cast<uint8_t>(Opcode::kChunk)) {
      return at_offset(framed->offset,
                       where + "no Chunk record there but " + opcode_name(framed->opcode));
    }
    auto parsed = parse_framed(*framed);
    if (!parsed) return parsed.error();
    auto records = decompress_chunk(std::get<Chunk>(**parsed));
    if (!records) return at_offset(framed->offset, records.error().message);
    return read_chunk_records(framed->offset, records.value());
  }

  std::optional<Error> read_chunk_records(uint64_t chunk_offset, std::span<const uint8_t> inner) {
    size_t pos = 0;
    while (pos < inner.size()) {
      auto framed = next_framed(inner, pos, 0, "chunk");
      if (!framed)
        return at_offset(chunk_offset, "Chunk record: records at " + framed.error().message);
      auto parsed = parse_framed(*framed);
      if (!parsed)
        return at_offset(chunk_offset, "Chunk record: records at " + parsed.error().message);
      if (parsed->has_value()) take_data_record(std::move(**parsed));
    }
    return std::nullopt;
  }

  void finish() {
    for (auto& [id, schema] : schemas_) out_.schemas.push_back(std::move(schema));
    for (auto& [id, channel] : channels_) out_.channels.push_back(std::move(channel));
    std::stable_sort(
        out_.messages.begin(), out_.messages.end(),
        [](const Message& a, const Message& b) { return a.log_time_ns < b.log_time_ns; });
  }

  std::span<const uint8_t> file_;
  Footer footer_;
  uint64_t footer_offset_ = 0;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  std::vector<std::pair<ChunkIndex, uint64_t>> chunk_indexes_;  // with the record's offset
  IndexedFile out_;
};

}  // namespace

Result<IndexedFile> read_indexed(std::span<const uint8_t> file) {
  try {
    return IndexedReader(file).run();
  } catch (const std::exception& e) {  // allocation failure: every length is bounded first
    return Error{std::string("out of memory reading the file: ") + e.what()};
  }
}

}  // namespace vireo::flightlog
