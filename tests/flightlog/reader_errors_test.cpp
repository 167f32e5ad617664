// Bad input to both readers: every refusal an error value naming offset, record and field.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "flightlog/bytes.h"
#include "flightlog/chunk.h"
#include "flightlog/codec.h"
#include "flightlog/indexed_reader.h"
#include "flightlog/stream_reader.h"
#include "flightlog/writer.h"

namespace vireo::flightlog {
namespace {

Bytes with_magic(std::vector<Record> records, bool trailing = true) {
  Bytes file(std::begin(kMagic), std::end(kMagic));
  for (const Record& r : records) append_record(r, file);
  if (trailing) file.insert(file.end(), std::begin(kMagic), std::end(kMagic));
  return file;
}

// Header at 8 (17 bytes with empty strings), then whatever the test appends at 25.
constexpr uint64_t kAfterHeader = 8 + 9 + 8;

std::string streamed_error(const Bytes& file) {
  const StreamedFile streamed = read_streamed(file);
  return streamed.error ? streamed.error->message : "no error";
}

TEST(FlightlogReaderErrors, NotMcap) {
  EXPECT_EQ(streamed_error(Bytes{'h', 'e', 'l', 'l', 'o'}),
            "offset 0: not an MCAP file (no leading magic)");
  EXPECT_EQ(read_indexed(Bytes{}).error().message,
            "offset 0: not a complete MCAP file (no leading or trailing magic)");
}

TEST(FlightlogReaderErrors, Lz4ChunksAreRefusedByName) {
  Chunk chunk;
  chunk.compression = "lz4";
  chunk.uncompressed_size = 3;
  chunk.records = {1, 2, 3};
  EXPECT_EQ(
      streamed_error(with_magic({Header{}, chunk})),
      "offset 25: Chunk record: compression \"lz4\" is not supported (only \"\" and \"zstd\")");
}

TEST(FlightlogReaderErrors, ContentLengthPastTheEndOfTheFile) {
  Bytes file = with_magic({Header{}}, false);
  ByteWriter w;
  w.u8(static_cast<uint8_t>(Opcode::kMessage));
  w.u64(999999);
  w.u64(0);
  file.insert(file.end(), w.bytes().begin(), w.bytes().end());
  const StreamedFile streamed = read_streamed(file);
  ASSERT_TRUE(streamed.error);
  EXPECT_EQ(streamed.error->message,
            "offset 25: Message record: content length 999999 runs past the end of the file (8 "
            "bytes remain)");
  EXPECT_EQ(streamed.complete_bytes, kAfterHeader);
  ASSERT_EQ(streamed.records.size(), 1u);  // the Header
}

TEST(FlightlogReaderErrors, ChunkCompressedSizePastTheEndOfTheRecord) {
  Chunk chunk;
  chunk.uncompressed_size = 2;
  chunk.records = {1, 2};
  Bytes file = with_magic({Header{}, chunk});
  // records' u64 length sits after 8 + 8 + 8 + 4 + 4 bytes of fields.
  const size_t length_at = kAfterHeader + 9 + 32;
  file[length_at] = 0x3F;  // little-endian 0x423F = 16959
  file[length_at + 1] = 0x42;
  EXPECT_EQ(streamed_error(file),
            "offset 25: Chunk record: compressed size 16959 runs past the end of the record (2 "
            "bytes remain)");
}

Chunk zstd_chunk(uint64_t claimed_size) {
  Chunk chunk;
  chunk.compression = "zstd";
  chunk.uncompressed_size = claimed_size;
  chunk.records = zstd_compress(Bytes(100, 7), 3);
  return chunk;
}

TEST(FlightlogReaderErrors, ZstdSizesMustMatchTheClaim) {
  EXPECT_EQ(streamed_error(with_magic({Header{}, zstd_chunk(50)})),
            "offset 25: Chunk record: zstd data decompresses to more than uncompressed_size 50");
  EXPECT_EQ(streamed_error(with_magic({Header{}, zstd_chunk(200)})),
            "offset 25: Chunk record: zstd data decompresses to 100 bytes, uncompressed_size says "
            "200");
  EXPECT_EQ(streamed_error(with_magic({Header{}, zstd_chunk(uint64_t{1} << 40)})),
            "offset 25: Chunk record: uncompressed_size 1099511627776 is over the 1073741824-byte "
            "limit");
  Chunk garbage = zstd_chunk(100);
  garbage.records = {1, 2, 3};
  EXPECT_EQ(
      streamed_error(with_magic({Header{}, garbage})).rfind("offset 25: Chunk record: zstd: ", 0),
      0u);
}

TEST(FlightlogReaderErrors, ChunkCrcMismatch) {
  Chunk chunk;
  chunk.uncompressed_size = 0;
  chunk.uncompressed_crc = 1234;
  EXPECT_EQ(streamed_error(with_magic({Header{}, chunk})),
            "offset 25: Chunk record: uncompressed_crc 1234 does not match the records (0)");
}

TEST(FlightlogReaderErrors, RecordInsideAChunkCutShort) {
  Bytes inner;
  append_record(Message{1, 2, 3, 4, Bytes{5}}, inner);
  inner.resize(inner.size() - 10);
  Chunk chunk;
  chunk.uncompressed_size = inner.size();
  chunk.records = inner;
  EXPECT_EQ(streamed_error(with_magic({Header{}, chunk})),
            "offset 25: Chunk record: records at offset 0: Message record: content length 23 "
            "runs past the end of the chunk (13 bytes remain)");
}

TEST(FlightlogReaderErrors, DataSectionCrcMismatch) {
  EXPECT_EQ(streamed_error(with_magic({Header{}, DataEnd{77}, Footer{}})),
            "offset 25: DataEnd record: data_section_crc 77 does not match the data section (" +
                std::to_string(crc32_of(with_magic({Header{}}, false))) + ")");
}

TEST(FlightlogReaderErrors, FooterWithoutDataEnd) {
  EXPECT_EQ(streamed_error(with_magic({Header{}, Footer{}})),
            "offset 25: Footer record: no DataEnd record ends the data section");
}

TEST(FlightlogReaderErrors, SummaryCrcMismatchIsCaughtByBothReaders) {
  Bytes file;
  Writer writer(vector_sink(file), WriterOptions{});
  writer.add_channel("/a", "cdr", 0);
  writer.write_message(Message{1, 0, 10, 10, Bytes{1}});
  writer.finish();
  ASSERT_TRUE(read_indexed(file).ok());
  const StreamedFile streamed = read_streamed(file);
  ASSERT_FALSE(streamed.error) << streamed.error->message;
  const uint64_t summary_start = std::get<Footer>(streamed.records.back()).summary_start;
  file[summary_start + 9] ^= 0x01;  // the first summary record's first content byte
  const Result<IndexedFile> bad = read_indexed(file);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("Footer record: summary_crc "), std::string::npos)
      << bad.error().message;
  EXPECT_NE(streamed_error(file).find("does not match the summary"), std::string::npos);
}

TEST(FlightlogReaderErrors, UnknownRecordsAndPaddedRecordsAreSkipped) {
  Bytes file(std::begin(kMagic), std::end(kMagic));
  Bytes header;
  append_record(Header{"p", "l"}, header);
  header[1] += 3;  // content length: three pad bytes the reader must step over
  header.insert(header.end(), {0xAA, 0xBB, 0xCC});
  file.insert(file.end(), header.begin(), header.end());
  ByteWriter unknown;
  unknown.u8(0x80);
  unknown.u64(2);
  unknown.u16(0xFFFF);
  file.insert(file.end(), unknown.bytes().begin(), unknown.bytes().end());
  append_record(Metadata{"m", {{"k", "v"}}}, file);
  const StreamedFile streamed = read_streamed(file);
  ASSERT_TRUE(streamed.error);
  EXPECT_EQ(streamed.error->message, "offset " + std::to_string(file.size()) +
                                         ": file ends without a Footer record (truncated?)");
  ASSERT_EQ(streamed.records.size(), 2u);
  EXPECT_EQ(std::get<Header>(streamed.records[0]).library, "l");
  EXPECT_EQ(std::get<Metadata>(streamed.records[1]).metadata.at("k"), "v");
  EXPECT_EQ(streamed.complete_bytes, file.size());
}

TEST(FlightlogReaderErrors, ChunkIndexPointingPastTheFile) {
  ChunkIndex index;
  index.chunk_start_offset = 1'000'000;
  const uint64_t summary_start = kAfterHeader + 13;  // after DataEnd
  // A 24-byte Schema first, so that the ChunkIndex record is at 38 + 24 = 62.
  const Bytes file =
      with_magic({Header{}, DataEnd{}, Schema{1, "s", "", {}}, index, Footer{summary_start, 0, 0}});
  const Result<IndexedFile> indexed = read_indexed(file);
  ASSERT_FALSE(indexed.ok());
  EXPECT_EQ(indexed.error().message,
            "offset 62: ChunkIndex record for the chunk at 1000000: chunk_length 0 runs past the "
            "data section");
}

}  // namespace
}  // namespace vireo::flightlog
