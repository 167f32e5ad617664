#include "flightlog/stream_reader.h"

#include <algorithm>
#include <cstring>
#include <exception>
#include <string>

#include "flightlog/bytes.h"
#include "flightlog/chunk.h"
#include "flightlog/walk.h"

namespace vireo::flightlog {
namespace {

class StreamReader {
 public:
  StreamReader(std::span<const uint8_t> file, StreamedFile& out) : file_(file), out_(out) {}

  void run() {
    if (file_.size() < sizeof(kMagic) || std::memcmp(file_.data(), kMagic, sizeof(kMagic)) != 0) {
      out_.error = at_offset(0, "not an MCAP file (no leading magic)");
      return;
    }
    size_t pos = sizeof(kMagic);
    out_.complete_bytes = pos;
    while (!done_) {
      if (pos == file_.size()) {
        out_.error = at_offset(pos, "file ends without a Footer record (truncated?)");
        return;
      }
      auto framed = next_framed(file_, pos, 0, "file");
      if (!framed) {
        out_.error = framed.error();
        return;
      }
      if (auto error = top_level(*framed, pos)) {
        out_.error = std::move(*error);
        return;
      }
      out_.complete_bytes = pos;
    }
  }

 private:
  std::optional<Error> top_level(const FramedRecord& framed, size_t& pos) {
    auto parsed = parse_framed(framed);
    if (!parsed) return parsed.error();
    if (!parsed->has_value()) return std::nullopt;  // unknown opcode: skipped
    Record& record = **parsed;
    if (auto* chunk = std::get_if<Chunk>(&record)) return expand_chunk(framed.offset, *chunk);
    if (auto* end = std::get_if<DataEnd>(&record)) {
      if (auto error = check_data_crc(framed.offset, *end)) return error;
      summary_start_ = framed.end();
      seen_data_end_ = true;
    }
    if (auto* footer = std::get_if<Footer>(&record)) {
      // The specification requires it; without this a damaged DataEnd opcode would hide the
      // data section from its CRC.
      if (!seen_data_end_) {
        return at_offset(framed.offset, "Footer record: no DataEnd record ends the data section");
      }
      if (auto error = check_summary_crc(framed.offset, *footer)) return error;
      if (auto error = check_trailing_magic(pos)) return error;
      pos += sizeof(kMagic);
      done_ = true;
    }
    out_.records.push_back(std::move(record));
    return std::nullopt;
  }

  std::optional<Error> expand_chunk(uint64_t chunk_offset, const Chunk& chunk) {
    auto records = decompress_chunk(chunk);
    if (!records) return at_offset(chunk_offset, records.error().message);
    const std::span<const uint8_t> inner(records.value());
    size_t pos = 0;
    while (pos < inner.size()) {
      auto framed = next_framed(inner, pos, 0, "chunk");
      if (!framed) return in_chunk(chunk_offset, framed.error());
      auto parsed = parse_framed(*framed);
      if (!parsed) return in_chunk(chunk_offset, parsed.error());
      if (!parsed->has_value()) continue;
      if (std::holds_alternative<Chunk>(**parsed)) {
        return in_chunk(chunk_offset, at_offset(framed->offset, "a Chunk inside a chunk"));
      }
      out_.records.push_back(std::move(**parsed));
    }
    return std::nullopt;
  }

  static Error in_chunk(uint64_t chunk_offset, const Error& inner) {
    return at_offset(chunk_offset, "Chunk record: records at " + inner.message);
  }

  std::optional<Error> check_data_crc(uint64_t offset, const DataEnd& end) const {
    if (end.data_section_crc == 0) return std::nullopt;
    const uint32_t crc = crc32_of(file_.first(static_cast<size_t>(offset)));
    if (crc == end.data_section_crc) return std::nullopt;
    return at_offset(offset, "DataEnd record: data_section_crc " +
                                 std::to_string(end.data_section_crc) +
                                 " does not match the data section (" + std::to_string(crc) + ")");
  }

  std::optional<Error> check_summary_crc(uint64_t offset, const Footer& footer) const {
    if (footer.summary_crc == 0) return std::nullopt;
    const uint64_t start = footer.summary_start != 0 ? footer.summary_start : summary_start_;
    const uint64_t end = offset + 1 + 8 + 8 + 8;  // through summary_offset_start
    if (start > offset) {
      return at_offset(
          offset, "Footer record: summary_start " + std::to_string(start) + " is past the footer");
    }
    const uint32_t crc = crc32_of(file_.subspan(start, end - start));
    if (crc == footer.summary_crc) return std::nullopt;
    return at_offset(offset, "Footer record: summary_crc " + std::to_string(footer.summary_crc) +
                                 " does not match the summary (" + std::to_string(crc) + ")");
  }

  std::optional<Error> check_trailing_magic(size_t pos) const {
    if (file_.size() - pos >= sizeof(kMagic) &&
        std::memcmp(file_.data() + pos, kMagic, sizeof(kMagic)) == 0) {
      return std::nullopt;
    }
    return at_offset(pos, "no trailing magic after the Footer record");
  }

  std::span<const uint8_t> file_;
  StreamedFile& out_;
  uint64_t summary_start_ = 0;  // end of DataEnd: where a summary would begin
  bool seen_data_end_ = false;
  bool done_ = false;
};

}  // namespace

StreamedFile read_streamed(std::span<const uint8_t> file) {
  StreamedFile out;
  try {
    StreamReader(file, out).run();
  } catch (const std::exception& e) {  // allocation failure: every length is bounded first
    out.error = Error{std::string("out of memory reading the file: ") + e.what()};
  }
  return out;
}

}  // namespace vireo::flightlog
