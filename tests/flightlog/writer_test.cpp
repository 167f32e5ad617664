// The writer read back by both readers: exact payloads, chunk bounds, indexes, truncation.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "flightlog/codec.h"
#include "flightlog/indexed_reader.h"
#include "flightlog/stream_reader.h"
#include "flightlog/writer.h"

namespace vireo::flightlog {
namespace {

constexpr uint64_t kMs = 1'000'000;

// Messages every 100 ms on two channels, each payload distinct (its index in three bytes).
std::vector<Message> sample_messages(int count) {
  std::vector<Message> out;
  for (int i = 0; i < count; ++i) {
    const auto b = static_cast<uint8_t>(i);
    out.push_back(Message{static_cast<uint16_t>(1 + i % 2), static_cast<uint32_t>(i),
                          1'000 * kMs + static_cast<uint64_t>(i) * 100 * kMs,
                          1'000 * kMs + static_cast<uint64_t>(i) * 100 * kMs + 7,
                          Bytes{b, static_cast<uint8_t>(b ^ 0xFF), 42}});
  }
  return out;
}

Bytes write_file(const std::vector<Message>& messages, WriterOptions options = {}) {
  Bytes file;
  Writer writer(vector_sink(file), options);
  const uint16_t schema = writer.add_schema("vireo.Pose", "jsonschema", Bytes{'{', '}'});
  EXPECT_EQ(schema, 1);
  EXPECT_EQ(writer.add_channel("/pose", "json", schema, {{"frame", "body"}}), 1);
  EXPECT_EQ(writer.add_channel("/raw", "cdr", 0), 2);
  for (const Message& m : messages) writer.write_message(m);
  writer.finish();
  return file;
}

std::vector<Message> messages_of(const std::vector<Record>& records) {
  std::vector<Message> out;
  for (const Record& r : records) {
    if (const auto* m = std::get_if<Message>(&r)) out.push_back(*m);
  }
  return out;
}

void expect_same(const std::vector<Message>& got, const std::vector<Message>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].channel_id, want[i].channel_id) << i;
    EXPECT_EQ(got[i].sequence, want[i].sequence) << i;
    EXPECT_EQ(got[i].log_time_ns, want[i].log_time_ns) << i;
    EXPECT_EQ(got[i].publish_time_ns, want[i].publish_time_ns) << i;
    EXPECT_EQ(got[i].data, want[i].data) << i;
  }
}

// Two chunk groups sharing a schema: each chunk holds one group's channels only, a streamed
// reader meets every channel's schema and channel before its messages (the schema is copied into
// the second group), and the indexed reader gives every message back in log-time order.
TEST(FlightlogWriter, ChunkGroupsKeepTheirChannelsApartAndReadBackWhole) {
  Bytes file;
  Writer writer(vector_sink(file),
                WriterOptions{"test", "vireo flightlog", 300, 500 * kMs, true, 3});
  const uint16_t schema = writer.add_schema("vireo.Pose", "jsonschema", Bytes{'{', '}'});
  const uint16_t pose = writer.add_channel("/pose", "json", schema, {}, 0);
  const uint16_t image = writer.add_channel("/image", "json", schema, {}, 1);
  std::vector<Message> written;
  for (uint32_t i = 0; i < 60; ++i) {
    const uint16_t channel = i % 3 == 0 ? image : pose;
    Message m{channel, i, 1'000 * kMs + i * 50 * kMs, 0,
              Bytes(channel == image ? 100 : 10, static_cast<uint8_t>(i))};
    writer.write_message(m);
    written.push_back(m);
  }
  writer.finish();

  const auto streamed = read_streamed(file);
  ASSERT_FALSE(streamed.error) << streamed.error->message;
  std::vector<uint16_t> schemas_seen, channels_seen;
  int schema_records = 0;
  for (const Record& r : streamed.records) {
    if (const auto* s = std::get_if<Schema>(&r)) {
      ++schema_records;
      schemas_seen.push_back(s->id);
    }
    if (const auto* c = std::get_if<Channel>(&r)) {
      ASSERT_NE(std::find(schemas_seen.begin(), schemas_seen.end(), c->schema_id),
                schemas_seen.end());
      channels_seen.push_back(c->id);
    }
    if (const auto* m = std::get_if<Message>(&r)) {
      ASSERT_NE(std::find(channels_seen.begin(), channels_seen.end(), m->channel_id),
                channels_seen.end())
          << "message " << m->sequence << " before its channel";
    }
  }
  EXPECT_EQ(schema_records, 3);  // one in each group's first chunk, one in the summary
  EXPECT_EQ(messages_of(streamed.records).size(), written.size());

  const auto indexed = read_indexed(file);
  ASSERT_TRUE(indexed.ok()) << indexed.error().message;
  std::vector<Message> by_time = written;
  std::stable_sort(by_time.begin(), by_time.end(), [](const Message& a, const Message& b) {
    return a.log_time_ns < b.log_time_ns;
  });
  expect_same(indexed->messages, by_time);
  ASSERT_GT(indexed->chunk_indexes.size(), 4u);
  for (const ChunkIndex& c : indexed->chunk_indexes) {
    EXPECT_EQ(c.message_index_offsets.size(), 1u) << "a chunk holds one group's channel";
  }
}

TEST(FlightlogWriter, StreamedReadGivesBackEveryMessageByteExact) {
  const std::vector<Message> messages = sample_messages(30);
  const Bytes file = write_file(messages);
  const StreamedFile streamed = read_streamed(file);
  ASSERT_FALSE(streamed.error) << streamed.error->message;
  EXPECT_EQ(streamed.complete_bytes, file.size());
  expect_same(messages_of(streamed.records), messages);
  ASSERT_TRUE(std::holds_alternative<Header>(streamed.records.front()));
  EXPECT_EQ(std::get<Header>(streamed.records.front()).library, "vireo flightlog");
  EXPECT_TRUE(std::holds_alternative<Footer>(streamed.records.back()));
}

TEST(FlightlogWriter, IndexedReadFindsSchemasChannelsStatisticsAndChunks) {
  const std::vector<Message> messages = sample_messages(30);
  const Result<IndexedFile> indexed = read_indexed(write_file(messages));
  ASSERT_TRUE(indexed.ok()) << indexed.error().message;
  expect_same(indexed->messages, messages);
  ASSERT_EQ(indexed->schemas.size(), 1u);
  EXPECT_EQ(indexed->schemas[0].name, "vireo.Pose");
  EXPECT_EQ(indexed->schemas[0].data, (Bytes{'{', '}'}));
  ASSERT_EQ(indexed->channels.size(), 2u);
  EXPECT_EQ(indexed->channels[0].topic, "/pose");
  EXPECT_EQ(indexed->channels[0].metadata, (StringMap{{"frame", "body"}}));
  EXPECT_EQ(indexed->channels[1].schema_id, 0);
  ASSERT_TRUE(indexed->statistics);
  const Statistics& s = *indexed->statistics;
  EXPECT_EQ(s.message_count, 30u);
  EXPECT_EQ(s.schema_count, 1);
  EXPECT_EQ(s.channel_count, 2u);
  // 0.5 s chunks of messages every 0.1 s: five messages each, 3 s of messages.
  EXPECT_EQ(s.chunk_count, 6u);
  EXPECT_EQ(indexed->chunk_indexes.size(), 6u);
  EXPECT_EQ(s.message_start_time_ns, 1'000 * kMs);
  EXPECT_EQ(s.message_end_time_ns, 3'900 * kMs);
  EXPECT_EQ(s.channel_message_counts, (std::map<uint16_t, uint64_t>{{1, 15}, {2, 15}}));
  EXPECT_EQ(indexed->chunk_indexes[1].message_start_time_ns, 1'500 * kMs);
  EXPECT_EQ(indexed->chunk_indexes[1].message_end_time_ns, 1'900 * kMs);
  EXPECT_EQ(indexed->chunk_indexes[1].compression, "zstd");
}

TEST(FlightlogWriter, IndexedReadSortsMessagesByLogTimeKeepingTiesInFileOrder) {
  std::vector<Message> messages = sample_messages(4);
  messages[0].log_time_ns = 50;
  messages[1].log_time_ns = 10;
  messages[2].log_time_ns = 50;
  messages[3].log_time_ns = 10;
  const Result<IndexedFile> indexed = read_indexed(write_file(messages));
  ASSERT_TRUE(indexed.ok()) << indexed.error().message;
  ASSERT_EQ(indexed->messages.size(), 4u);
  std::vector<uint32_t> sequences;
  for (const Message& m : indexed->messages) sequences.push_back(m.sequence);
  EXPECT_EQ(sequences, (std::vector<uint32_t>{1, 3, 0, 2}));
}

TEST(FlightlogWriter, ChunksCloseOnceTheirRecordsReachTheSizeBound) {
  WriterOptions options;
  options.chunk_size_bytes = 200;
  options.compress = false;
  options.chunk_duration_ns = 3'600'000 * kMs;  // only the size bound acts
  const Result<IndexedFile> indexed = read_indexed(write_file(sample_messages(20), options));
  ASSERT_TRUE(indexed.ok()) << indexed.error().message;
  // A message record is 9 + 22 + 3 = 34 bytes; the first chunk also holds the schema (45
  // bytes) and the two channels (51 and 32): 3 + 6 + 6 + 5 messages.
  ASSERT_EQ(indexed->chunk_indexes.size(), 4u);
  EXPECT_EQ(indexed->chunk_indexes[0].uncompressed_size, 45u + 51 + 32 + 34 * 3);
  EXPECT_EQ(indexed->chunk_indexes[1].uncompressed_size, 34u * 6);
  EXPECT_EQ(indexed->chunk_indexes[3].uncompressed_size, 34u * 5);
  EXPECT_EQ(indexed->chunk_indexes[0].compression, "");
  EXPECT_EQ(indexed->messages.size(), 20u);
}

TEST(FlightlogWriter, CallerClosesAChunkOnceItsFirstMessageIsHalfASecondOld) {
  Bytes file;
  Writer writer(vector_sink(file), WriterOptions{});
  writer.add_channel("/imu", "cdr", 0);
  writer.write_message(Message{1, 0, 1'000 * kMs, 1'000 * kMs, Bytes{9}});
  const uint64_t before = writer.bytes_written();
  writer.close_chunk_if_older_than(1'499 * kMs);
  EXPECT_EQ(writer.bytes_written(), before);
  writer.close_chunk_if_older_than(1'500 * kMs);
  EXPECT_GT(writer.bytes_written(), before);
  EXPECT_EQ(file.size(), writer.bytes_written());
  // What reached the sink reads back without a footer: the recorder could lose power now.
  const StreamedFile streamed = read_streamed(file);
  ASSERT_TRUE(streamed.error);
  EXPECT_EQ(streamed.error->message, "offset " + std::to_string(file.size()) +
                                         ": file ends without a Footer record (truncated?)");
  ASSERT_EQ(messages_of(streamed.records).size(), 1u);
  EXPECT_EQ(messages_of(streamed.records)[0].data, Bytes{9});
}

TEST(FlightlogWriter, AttachmentsAndMetadataAreIndexedAtTheirRecords) {
  Bytes file;
  Writer writer(vector_sink(file), WriterOptions{});
  writer.write_attachment(Attachment{5, 6, "sensor.yaml", "text/yaml", Bytes{'a', 'b'}, 0});
  writer.write_metadata(Metadata{"flight", {{"pilot", "kim"}}});
  writer.finish();
  const Result<IndexedFile> indexed = read_indexed(file);
  ASSERT_TRUE(indexed.ok()) << indexed.error().message;
  ASSERT_EQ(indexed->attachment_indexes.size(), 1u);
  ASSERT_EQ(indexed->metadata_indexes.size(), 1u);
  const AttachmentIndex& a = indexed->attachment_indexes[0];
  EXPECT_EQ(a.name, "sensor.yaml");
  EXPECT_EQ(a.data_size, 2u);
  EXPECT_EQ(file[a.offset], static_cast<uint8_t>(Opcode::kAttachment));
  auto attachment =
      parse_record(file[a.offset], std::span(file).subspan(a.offset + 9, a.length - 9));
  ASSERT_TRUE(attachment.ok()) << attachment.error().message;
  EXPECT_EQ(std::get<Attachment>(**attachment).data, (Bytes{'a', 'b'}));
  EXPECT_NE(std::get<Attachment>(**attachment).crc, 0u);
  const MetadataIndex& m = indexed->metadata_indexes[0];
  EXPECT_EQ(m.name, "flight");
  EXPECT_EQ(file[m.offset], static_cast<uint8_t>(Opcode::kMetadata));
  EXPECT_EQ(indexed->statistics->attachment_count, 1u);
  EXPECT_EQ(indexed->statistics->metadata_count, 1u);
}

TEST(FlightlogWriter, EveryTruncationReadsStreamedToAPrefixOfTheMessages) {
  const std::vector<Message> messages = sample_messages(30);
  const Bytes file = write_file(messages);
  size_t cuts = 0, most_messages = 0;
  for (size_t cut = 0; cut < file.size(); cut += 7, ++cuts) {
    const StreamedFile streamed = read_streamed(std::span(file).first(cut));
    ASSERT_TRUE(streamed.error) << "cut at " << cut;
    EXPECT_LE(streamed.complete_bytes, cut);
    const std::vector<Message> got = messages_of(streamed.records);
    ASSERT_LE(got.size(), messages.size());
    most_messages = std::max(most_messages, got.size());
    expect_same(got, std::vector<Message>(messages.begin(), messages.begin() + got.size()));
    EXPECT_FALSE(read_indexed(std::span(file).first(cut)).ok()) << "cut at " << cut;
  }
  EXPECT_EQ(cuts, (file.size() + 6) / 7);
  EXPECT_EQ(most_messages, messages.size());  // cuts in the summary keep every message
}

TEST(FlightlogWriter, EveryFlippedBitIsCaughtByTheStreamedReader) {
  // The data section CRC, chunk CRCs, the summary CRC and the magic together cover every byte.
  const Bytes file = write_file(sample_messages(12));
  for (size_t at = 0; at < file.size(); ++at) {
    Bytes bad = file;
    bad[at] ^= 0x10;
    EXPECT_TRUE(read_streamed(bad).error) << "flip at " << at;
    (void)read_indexed(bad);  // need not notice flips in chunks it skips, but must not crash
  }
}

}  // namespace
}  // namespace vireo::flightlog
