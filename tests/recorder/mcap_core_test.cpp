// The independent reader (issue 17): what the recorder writes is read by the MCAP project's own
// library (@mcap/core, tests/mcap_js/check.mjs) indexed and streamed, CRCs, indexes and statistics
// checked, every message validated against its channel's JSON Schema. And the check can fail: a
// flipped byte in a chunk, a message its schema refuses and a truncated file are each rejected.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <variant>

#include "flightlog/indexed_reader.h"
#include "flightlog/writer.h"
#include "logjson/logjson.h"
#include "protocol/codec.h"
#include "protocol/random_fill.h"
#include "recorder/recorder.h"
#include "support/mcap_core.h"

namespace vireo::recorder {
namespace {

namespace fs = std::filesystem;
using test_support::McapCoreAccepts;
using test_support::RunMcapCore;

struct TempDir {
  fs::path path = fs::temp_directory_path() /
                  ("vireo-mcapjs-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
  static inline int counter = 0;
};

flightlog::Bytes read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const flightlog::Bytes& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

flightlog::Bytes bytes_of(const std::string& s) {
  return {s.begin(), s.end()};
}

constexpr std::int64_t kStart_ns = 1'700'000'000'000'000'000;

/// A random message of the variant's alternative `index` (protocol/random_fill.h: extremes,
/// NaN and ±inf, non-UTF-8 strings, full-length lists).
protocol::Message random_message(std::size_t index, std::mt19937_64& rng) {
  return [&]<std::size_t... I>(std::index_sequence<I...>) {
    protocol::Message m;
    ((index == I
          ? (m = protocol::testing::random_value<std::variant_alternative_t<I, protocol::Message>>(
                 rng),
             0)
          : 0),
     ...);
    return m;
  }
  (std::make_index_sequence<std::variant_size_v<protocol::Message>>{});
}

/// A recording of every link message type on two topics each, 30 messages per topic over 4 s
/// of log time (several chunks), with two attachments and the metadata record.
fs::path record_every_type(const fs::path& dir, std::uint64_t* written = nullptr) {
  const fs::path file = dir / "flight.mcap";
  auto opened = Recorder::open(
      file, {}, {{"agent_version", "test"}, {"source", "sim:manual"}, {"seed", "7"}});
  EXPECT_TRUE(opened.ok()) << opened.error();
  if (!opened.ok()) return file;
  auto& rec = *opened;
  std::mt19937_64 rng(17);
  constexpr int kPerTopic = 30;
  for (int i = 0; i < kPerTopic; ++i) {
    for (std::size_t type = 0; type < std::variant_size_v<protocol::Message>; ++type) {
      const protocol::Message m = random_message(type, rng);
      const std::string name = protocol::to_string(protocol::type_of(m));
      const std::int64_t t = kStart_ns + i * 133'000'000LL + static_cast<std::int64_t>(type);
      rec->record("/vireo/" + name, t, m);
      rec->record("/replay/" + name, t + 1000, random_message(type, rng));
    }
  }
  rec->attach("controllers/pan.json", "application/json", kStart_ns + 5,
              bytes_of(R"({"name": "pan", "rules": ["if err is NEG then pan is LEFT"]})"));
  flightlog::Bytes binary(4096);
  for (auto& b : binary) b = static_cast<std::uint8_t>(rng());
  rec->attach("calibration/omni.bin", "application/octet-stream", kStart_ns + 6, binary);
  rec->close();
  const RecorderStats s = rec->stats();
  EXPECT_EQ(s.error, "");
  EXPECT_EQ(s.written, 2u * kPerTopic * std::variant_size_v<protocol::Message>);
  if (written) *written = s.written;
  return file;
}

TEST(McapCore, AcceptsARecordingOfEveryMessageType) {
  TempDir dir;
  std::uint64_t written = 0;
  const fs::path file = record_every_type(dir.path, &written);
  const auto bytes = read_bytes(file);
  auto ours = flightlog::read_indexed(bytes);
  ASSERT_TRUE(ours.ok()) << ours.error().message;
  EXPECT_GT(ours->chunk_indexes.size(), 3u);  // several chunks, each checked
  const auto run = RunMcapCore(file);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  const std::string expected = std::to_string(written) + " messages on " +
                               std::to_string(2 * std::variant_size_v<protocol::Message>) +
                               " channels, 2 attachments, 1 metadata, ok";
  EXPECT_NE(run.output.find(expected), std::string::npos) << run.output;
}

TEST(McapCore, AcceptsAnEmptyRecording) {
  TempDir dir;
  const fs::path file = dir.path / "empty.mcap";
  auto rec = Recorder::open(file, {}, {{"agent_version", "test"}});
  ASSERT_TRUE(rec.ok()) << rec.error();
  (*rec)->close();
  EXPECT_TRUE(McapCoreAccepts(file));
}

TEST(McapCore, RejectsAFlippedByteInACompressedChunk) {
  TempDir dir;
  const fs::path good = record_every_type(dir.path);
  auto bytes = read_bytes(good);
  auto ours = flightlog::read_indexed(bytes);
  ASSERT_TRUE(ours.ok()) << ours.error().message;
  const flightlog::ChunkIndex& c = ours->chunk_indexes[1];
  bytes[c.chunk_start_offset + c.chunk_length / 2] ^= 0x10;
  const fs::path bad = dir.path / "flipped.mcap";
  write_bytes(bad, bytes);
  const auto run = RunMcapCore(bad);
  EXPECT_EQ(run.exit_code, 1) << run.output;
}

// A stored (uncompressed) chunk whose message text has one digit changed: still JSON, still
// within its schema, so only the chunk's CRC can tell.
TEST(McapCore, RejectsAFlippedByteInAChunkByItsCrc) {
  flightlog::Bytes bytes;
  flightlog::Writer w(flightlog::vector_sink(bytes), {.profile = "vireo", .compress = false});
  const std::string schema = logjson::dump(
      logjson::json_schema<protocol::CommandAck>("vireo.command_ack", "Vireo link message"));
  const auto schema_id = w.add_schema("vireo.command_ack", "jsonschema", bytes_of(schema));
  const auto channel = w.add_channel("/vireo/acks", "json", schema_id);
  for (std::uint32_t i = 0; i < 3; ++i) {
    const protocol::CommandAck ack{1000 + i, protocol::AckResult::applied, ""};
    w.write_message({channel, i, static_cast<std::uint64_t>(kStart_ns) + i,
                     static_cast<std::uint64_t>(kStart_ns) + i,
                     bytes_of(logjson::dump(logjson::to_json(ack)))});
  }
  w.finish();
  TempDir dir;
  write_bytes(dir.path / "good.mcap", bytes);
  ASSERT_TRUE(McapCoreAccepts(dir.path / "good.mcap"));
  const std::string text(bytes.begin(), bytes.end());
  const std::size_t at = text.find("1001");
  ASSERT_NE(at, std::string::npos);
  bytes[at + 3] = '7';  // 1001 -> 1007
  write_bytes(dir.path / "flipped.mcap", bytes);
  const auto run = RunMcapCore(dir.path / "flipped.mcap");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("Incorrect chunk CRC"), std::string::npos) << run.output;
}

TEST(McapCore, RejectsAMessageItsSchemaRefusesNamingTheChannel) {
  flightlog::Bytes bytes;
  flightlog::Writer w(flightlog::vector_sink(bytes), {.profile = "vireo"});
  const std::string schema = logjson::dump(
      logjson::json_schema<protocol::TrackingState>("vireo.tracking_state", "Vireo link message"));
  const auto schema_id = w.add_schema("vireo.tracking_state", "jsonschema", bytes_of(schema));
  const auto channel = w.add_channel("/vireo/tracking", "json", schema_id);
  std::mt19937_64 rng(3);
  const auto good = protocol::testing::random_value<protocol::TrackingState>(rng);
  w.write_message({channel, 0, static_cast<std::uint64_t>(kStart_ns),
                   static_cast<std::uint64_t>(kStart_ns),
                   bytes_of(logjson::dump(logjson::to_json(good)))});
  auto wrong = logjson::to_json(good);
  wrong["u_px"] = "three hundred";  // a number in the schema
  w.write_message({channel, 1, static_cast<std::uint64_t>(kStart_ns) + 7,
                   static_cast<std::uint64_t>(kStart_ns) + 7, bytes_of(logjson::dump(wrong))});
  w.finish();
  TempDir dir;
  write_bytes(dir.path / "wrong.mcap", bytes);
  const auto run = RunMcapCore(dir.path / "wrong.mcap");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("channel 1 (/vireo/tracking) message 1 (log time " +
                            std::to_string(kStart_ns + 7) +
                            "): violates schema "
                            "\"vireo.tracking_state\": /u_px"),
            std::string::npos)
      << run.output;
}

// Any channel's schema, not only the link's: a foxglove.CompressedImage-shaped channel (the
// thumbnails to come) whose `data` must be base64 (contentEncoding, which Ajv only annotates).
TEST(McapCore, ValidatesAnyChannelsSchemaBase64ContentIncluded) {
  const std::string schema = R"({
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "foxglove.CompressedImage", "type": "object",
    "properties": {
      "timestamp": {"type": "object", "properties": {"sec": {"type": "integer", "minimum": 0},
                    "nsec": {"type": "integer", "minimum": 0}}, "required": ["sec", "nsec"]},
      "frame_id": {"type": "string"},
      "data": {"type": "string", "contentEncoding": "base64"},
      "format": {"type": "string"}},
    "required": ["timestamp", "frame_id", "data", "format"]})";
  auto file = [&](const std::string& data) {
    flightlog::Bytes bytes;
    flightlog::Writer w(flightlog::vector_sink(bytes), {.profile = "vireo"});
    const auto id = w.add_schema("foxglove.CompressedImage", "jsonschema", bytes_of(schema));
    const auto channel = w.add_channel("/vireo/thumbnails/omni", "json", id);
    w.write_message({channel, 0, static_cast<std::uint64_t>(kStart_ns),
                     static_cast<std::uint64_t>(kStart_ns),
                     bytes_of(R"({"timestamp": {"sec": 1700000000, "nsec": 5}, "frame_id": "omni",)"
                              R"( "format": "jpeg", "data": ")" +
                              data + "\"}")});
    w.write_attachment({static_cast<std::uint64_t>(kStart_ns),
                        static_cast<std::uint64_t>(kStart_ns), "a.txt", "text/plain",
                        bytes_of("hello"), 0});
    w.write_metadata({"vireo", {{"agent_version", "test"}}});
    w.finish();
    return bytes;
  };
  TempDir dir;
  write_bytes(dir.path / "good.mcap", file("/9j/4AAQSkZJRg=="));
  EXPECT_TRUE(McapCoreAccepts(dir.path / "good.mcap"));
  write_bytes(dir.path / "bad.mcap", file("not base64!"));
  const auto run = RunMcapCore(dir.path / "bad.mcap");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("/vireo/thumbnails/omni"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("/data: not base64"), std::string::npos) << run.output;
}

TEST(McapCore, RejectsATruncatedFile) {
  TempDir dir;
  const fs::path good = record_every_type(dir.path);
  auto bytes = read_bytes(good);
  for (const std::size_t keep : {bytes.size() - 1, bytes.size() / 2}) {
    flightlog::Bytes cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(keep));
    const fs::path bad = dir.path / ("cut-" + std::to_string(keep) + ".mcap");
    write_bytes(bad, cut);
    const auto run = RunMcapCore(bad);
    EXPECT_EQ(run.exit_code, 1) << keep << " bytes: " << run.output;
    EXPECT_NE(run.output.find("indexed read"), std::string::npos)
        << keep << " bytes: " << run.output;
  }
}

TEST(McapCore, RefusesAFileThatIsNotMcap) {
  TempDir dir;
  write_bytes(dir.path / "text.mcap", bytes_of(std::string(200, 'x')));
  EXPECT_FALSE(McapCoreAccepts(dir.path / "text.mcap"));
  EXPECT_FALSE(McapCoreAccepts(dir.path / "missing.mcap"));
}

}  // namespace
}  // namespace vireo::recorder
