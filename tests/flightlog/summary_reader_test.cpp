// Reading lazily through the summary (summary_reader.h): the same schemas, channels, statistics
// and indexes as read_indexed, each chunk and each MessageIndex on its own, the Attachment and
// Metadata records the indexes point at; a file without a summary is refused, naming why.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "flightlog/indexed_reader.h"
#include "flightlog/summary_reader.h"
#include "flightlog/walk.h"
#include "flightlog/writer.h"

namespace vireo::flightlog {
namespace {

constexpr uint64_t kMs = 1'000'000;

// 40 messages, 100 ms apart, on /a (every one) and /b (every 4th); chunks of 0.5 s.
Bytes sample_file() {
  Bytes file;
  Writer w(vector_sink(file), {.profile = "test"});
  const uint16_t s = w.add_schema("s", "jsonschema", {'{', '}'});
  const uint16_t a = w.add_channel("/a", "json", s);
  const uint16_t b = w.add_channel("/b", "json", s);
  w.write_metadata({"vireo", {{"seed", "3"}}});
  for (uint32_t i = 0; i < 40; ++i) {
    const uint64_t t = 1000 * kMs + i * 100 * kMs;
    w.write_message({a, i, t, t, {static_cast<uint8_t>(i)}});
    if (i % 4 == 0) w.write_message({b, i / 4, t + 1, t + 1, {static_cast<uint8_t>(100 + i)}});
  }
  w.write_attachment(
      {1500 * kMs, 1500 * kMs, "controllers/pan.v1.json", "application/json", {'{', '}'}, 0});
  w.finish();
  return file;
}

TEST(SummaryReader, SameSummaryAsTheIndexedReaderWithoutReadingChunks) {
  const Bytes file = sample_file();
  auto summary = read_summary(file);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  auto indexed = read_indexed(file);
  ASSERT_TRUE(indexed.ok());
  ASSERT_EQ(summary->channels.size(), 2u);
  EXPECT_EQ(summary->channels[1].topic, "/b");
  EXPECT_EQ(summary->schemas.size(), 1u);
  ASSERT_TRUE(summary->statistics);
  EXPECT_EQ(summary->statistics->message_count, 50u);
  EXPECT_EQ(summary->chunk_indexes.size(), indexed->chunk_indexes.size());
  EXPECT_EQ(summary->attachment_indexes.size(), 1u);
  ASSERT_EQ(summary->metadata_indexes.size(), 1u);

  auto metadata = read_record_at(file, summary->metadata_indexes[0].offset);
  ASSERT_TRUE(metadata.ok());
  EXPECT_EQ(std::get<Metadata>(*metadata).metadata.at("seed"), "3");
  auto attachment = read_record_at(file, summary->attachment_indexes[0].offset);
  ASSERT_TRUE(attachment.ok());
  EXPECT_EQ(std::get<Attachment>(*attachment).name, "controllers/pan.v1.json");
}

TEST(SummaryReader, ChunksAndMessageIndexesOneAtATime) {
  const Bytes file = sample_file();
  auto summary = read_summary(file);
  ASSERT_TRUE(summary.ok());
  std::vector<MessageView> messages;
  std::uint64_t indexed_b = 0;
  for (const ChunkIndex& index : summary->chunk_indexes) {
    auto records = read_chunk_at(file, index);
    ASSERT_TRUE(records.ok()) << records.error().message;
    size_t pos = 0;
    while (pos < records->size()) {
      auto framed = next_framed(*records, pos, 0, "chunk");
      ASSERT_TRUE(framed.ok());
      MessageView view;
      if (framed->opcode == static_cast<uint8_t>(Opcode::kMessage)) {
        ASSERT_TRUE(view_message(framed->content, view));
        messages.push_back(view);
        EXPECT_EQ(view.data.size(), 1u);
      }
    }
    auto b = read_message_index(file, index, 2);
    ASSERT_TRUE(b.ok());
    indexed_b += b->log_time_ns_and_offset.size();
    EXPECT_EQ(b->log_time_ns_and_offset.empty(), !index.message_index_offsets.contains(2));
  }
  ASSERT_EQ(messages.size(), 50u);
  EXPECT_EQ(indexed_b, 10u);
  EXPECT_EQ(messages[0].channel_id, 1);
  EXPECT_EQ(messages[0].log_time_ns, 1000 * kMs);
  EXPECT_EQ(messages[1].channel_id, 2);
  EXPECT_EQ(messages[1].log_time_ns, 1000 * kMs + 1);
}

TEST(SummaryReader, RefusesFilesWithoutASummaryAndBadIndexes) {
  Bytes file = sample_file();
  Bytes cut(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(file.size() / 2));
  auto none = read_summary(cut);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().message,
            "offset 0: not a complete MCAP file (no leading or trailing magic)");

  auto summary = read_summary(file);
  ASSERT_TRUE(summary.ok());
  ChunkIndex wrong = summary->chunk_indexes[0];
  wrong.chunk_start_offset = summary->attachment_indexes[0].offset;
  auto chunk = read_chunk_at(file, wrong);
  ASSERT_FALSE(chunk.ok());
  EXPECT_NE(chunk.error().message.find("ChunkIndex points at Attachment, not a Chunk record"),
            std::string::npos)
      << chunk.error().message;
  EXPECT_FALSE(read_record_at(file, file.size() + 5).ok());
}

}  // namespace
}  // namespace vireo::flightlog
