// Every suite variant rebuilt byte for byte from its .json, which lists every record except
// Chunk and MessageIndex, and the pad bytes: the official writer's data_section_crc and summary_crc
// then hold only if our encoding of every record matches the specification exactly, and both
// readers must give back the suite's expected output. This needs only the .json files, so it
// runs where the .mcap files are Git LFS pointers.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "flightlog/bytes.h"
#include "flightlog/codec.h"
#include "flightlog/record_json.h"
#include "flightlog/suite.h"

namespace vireo::flightlog {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace testing;  // NOLINT: the suite helpers

// Of the 416 variants, 108 write no chunks and 308 do ("ch").
constexpr size_t kUnchunkedVariants = 108;
constexpr size_t kChunkedVariants = 308;

bool has_tag(const fs::path& mcap, const std::string& tag) {
  const std::string name = mcap.stem().string() + "-";
  return name.find("-" + tag + "-") != std::string::npos;
}

// Found by solving the data section CRC of NoData-pad-st-sum for its 3 unknown bytes; every
// other padded variant's CRCs then confirm it.
constexpr uint8_t kPad[] = {0x01, 0xFF, 0xFF};

// "pad": the suite's writer extends records by bytes a reader must skip. Message and Footer
// cannot be extended; DataEnd, the chunk and the records inside it are written unpadded (the
// offsets in the .json say so).
void append(const Record& r, Bytes& file, bool pad) {
  const size_t start = file.size();
  append_record(r, file);
  if (!pad || std::holds_alternative<Message>(r) || std::holds_alternative<Footer>(r) ||
      std::holds_alternative<Chunk>(r) || std::holds_alternative<DataEnd>(r)) {
    return;
  }
  file.insert(file.end(), std::begin(kPad), std::end(kPad));
  uint64_t length = 0;
  for (int i = 7; i >= 0; --i) length = (length << 8) | file[start + 1 + i];
  length += sizeof(kPad);
  for (int i = 0; i < 8; ++i) file[start + 1 + i] = static_cast<uint8_t>(length >> (8 * i));
}

bool goes_in_chunk(const Record& r) {
  return std::holds_alternative<Schema>(r) || std::holds_alternative<Channel>(r) ||
         std::holds_alternative<Message>(r);
}

// The suite's writer puts the data section's schemas, channels and messages into one stored
// chunk ("ch"), followed by a MessageIndex per channel ("mx").
void append_chunk(const std::vector<Record>& inner, bool message_indexes, bool pad, Bytes& file) {
  Chunk chunk;
  std::map<uint16_t, MessageIndex> indexes;
  bool any_message = false;
  for (const Record& r : inner) {
    if (const auto* m = std::get_if<Message>(&r)) {
      MessageIndex& index = indexes[m->channel_id];
      index.channel_id = m->channel_id;
      index.log_time_ns_and_offset.emplace_back(m->log_time_ns, chunk.records.size());
      chunk.message_start_time_ns =
          any_message ? std::min(chunk.message_start_time_ns, m->log_time_ns) : m->log_time_ns;
      chunk.message_end_time_ns = std::max(chunk.message_end_time_ns, m->log_time_ns);
      any_message = true;
    }
    append_record(r, chunk.records);
  }
  chunk.uncompressed_size = chunk.records.size();
  chunk.uncompressed_crc = crc32_of(chunk.records);
  append_record(chunk, file);
  if (!message_indexes) return;
  for (const auto& [id, index] : indexes) append(index, file, pad);
}

Bytes rebuild(const json& records, bool chunked, bool message_indexes, bool pad) {
  Bytes file(std::begin(kMagic), std::end(kMagic));
  std::vector<Record> inner;
  bool in_data_section = true;
  for (const json& r : records) {
    Record record = record_from_json(r);
    if (chunked && in_data_section && goes_in_chunk(record)) {
      inner.push_back(std::move(record));
      continue;
    }
    if (std::holds_alternative<DataEnd>(record)) {
      if (!inner.empty()) append_chunk(inner, message_indexes, pad, file);
      in_data_section = false;
    }
    append(record, file, pad);
  }
  file.insert(file.end(), std::begin(kMagic), std::end(kMagic));
  return file;
}

// Non-zero CRCs are what make this a byte-exact check, not a round trip.
void expect_crcs_present(const StreamedFile& streamed) {
  bool data_crc = false, summary_crc = false;
  for (const Record& r : streamed.records) {
    if (const auto* end = std::get_if<DataEnd>(&r)) data_crc = end->data_section_crc != 0;
    if (const auto* footer = std::get_if<Footer>(&r)) summary_crc = footer->summary_crc != 0;
  }
  EXPECT_TRUE(data_crc);
  EXPECT_TRUE(summary_crc);
}

TEST(FlightlogRebuiltSuite, EveryVariantMatchesTheOfficialCrcsAndReadsBackAsExpected) {
  const fs::path root = VIREO_MCAP_CONFORMANCE_DIR;
  if (!fs::is_directory(root)) {
    GTEST_SKIP() << "MCAP conformance data not found at " << root
                 << " (set VIREO_MCAP_CONFORMANCE_DIR)";
  }
  size_t unchunked = 0, chunked = 0;
  for (const fs::path& path : suite_files(root)) {
    SCOPED_TRACE(path.filename().string());
    const bool in_chunks = has_tag(path, "ch");
    ++(in_chunks ? chunked : unchunked);
    const json expected = expected_records(path);
    const Bytes file = rebuild(expected, in_chunks, has_tag(path, "mx"), has_tag(path, "pad"));

    const StreamedFile streamed = read_streamed(file);
    ASSERT_FALSE(streamed.error) << streamed.error->message;
    EXPECT_EQ(streamed.complete_bytes, file.size());
    EXPECT_EQ(streamed_json(streamed), expected);
    expect_crcs_present(streamed);

    const Result<IndexedFile> indexed = read_indexed(file);
    ASSERT_TRUE(indexed.ok()) << indexed.error().message;
    EXPECT_EQ(indexed_json(indexed.value()), indexed_expectation(expected));
  }
  EXPECT_EQ(unchunked, kUnchunkedVariants);
  EXPECT_EQ(chunked, kChunkedVariants);
}

}  // namespace
}  // namespace vireo::flightlog
