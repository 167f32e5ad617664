// The flight recorder (issue 17): what it writes reads back exactly through the project's MCAP
// readers; a file read while recording (a kill -9 at that moment) holds everything older than
// half a second; a full queue drops and counts; a full disk stops the recording with its reason
// while record() goes on returning at once; a log is never overwritten.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <thread>

#include "flightlog/indexed_reader.h"
#include "flightlog/stream_reader.h"
#include "logjson/logjson.h"
#include "recorder/recorder.h"

namespace vireo::recorder {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

struct TempDir {
  fs::path path = fs::temp_directory_path() /
                  ("vireo-recorder-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
  static inline int counter = 0;
};

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

protocol::TrackingState tracking(int i) {
  protocol::TrackingState t;
  t.stamp_ns = 1'000'000'000 + i * 33'333'333LL;
  t.frame_sequence = static_cast<std::uint64_t>(i);
  t.state = 1;
  t.u_px = 300.25f + 0.1f * static_cast<float>(i);
  t.v_px = 200.5f;
  t.reason = i % 7 == 0 ? "coasting: 3 features" : "";
  t.pan_rules = {0, 12, 255};
  return t;
}

std::unique_ptr<Recorder> open(const fs::path& file, RecorderOptions options = {}) {
  auto r = Recorder::open(file, options, {{"agent_version", "test"}, {"source", "sim:manual"}});
  EXPECT_TRUE(r.ok()) << r.error();
  return r.ok() ? std::move(*r) : nullptr;
}

TEST(Recorder, WhatItWritesReadsBackExactlyThroughTheIndex) {
  TempDir dir;
  const fs::path file = dir.path / "flight.mcap";
  auto rec = open(file);
  ASSERT_TRUE(rec);
  // Two producer threads, three topics, as the agent's loops would.
  std::thread a([&] {
    for (int i = 0; i < 500; ++i) rec->record("/vireo/tracking", tracking(i).stamp_ns, tracking(i));
  });
  std::thread b([&] {
    for (int i = 0; i < 500; ++i) {
      protocol::AttitudeEstimate e;
      e.stamp_ns = 1'000'000'000 + i * 66'666'666LL;
      e.roll_rad = 0.01f * static_cast<float>(i);
      rec->record("/vireo/attitude", e.stamp_ns, e);
      protocol::CommandAck ack{static_cast<std::uint32_t>(i), protocol::AckResult::rejected,
                               "select_template: box is not finite"};
      rec->record("/vireo/acks", e.stamp_ns + 1, ack);
    }
  });
  a.join();
  b.join();
  const std::string controller = R"({"name": "pan"})";
  rec->attach("controllers/pan.v1.json", "application/json", 2'000'000'000,
              {controller.begin(), controller.end()});
  rec->close();
  const RecorderStats s = rec->stats();
  EXPECT_EQ(s.written, 1500u);
  EXPECT_EQ(s.dropped_full + s.dropped_failed + s.dropped_bad_time, 0u);
  EXPECT_TRUE(s.error.empty()) << s.error;

  const auto bytes = read_bytes(file);
  EXPECT_EQ(s.bytes, bytes.size());
  const auto f = flightlog::read_indexed(bytes);
  ASSERT_TRUE(f.ok()) << f.error().message;
  std::map<std::uint16_t, std::string> topic;
  for (const auto& c : f->channels) {
    EXPECT_EQ(c.message_encoding, "json");
    topic[c.id] = c.topic;
    const auto& schema = f->schemas.at(c.schema_id - 1);
    EXPECT_EQ(schema.encoding, "jsonschema");
    const auto j = logjson::Json::parse(schema.data.begin(), schema.data.end());
    EXPECT_EQ(j["title"], schema.name);
  }
  ASSERT_EQ(topic.size(), 3u);
  std::map<std::string, int> count;
  for (const auto& m : f->messages) {
    const std::string& t = topic.at(m.channel_id);
    ++count[t];
    if (t == "/vireo/tracking") {
      const auto back = logjson::from_json<protocol::TrackingState>(
          logjson::Json::parse(m.data.begin(), m.data.end()));
      ASSERT_TRUE(back.ok()) << back.error();
      EXPECT_EQ(*back, tracking(static_cast<int>(back->frame_sequence)));
      EXPECT_EQ(m.log_time_ns, static_cast<std::uint64_t>(back->stamp_ns));
    }
  }
  EXPECT_EQ(count["/vireo/tracking"], 500);
  EXPECT_EQ(count["/vireo/attitude"], 500);
  EXPECT_EQ(count["/vireo/acks"], 500);
  ASSERT_EQ(f->attachment_indexes.size(), 1u);
  EXPECT_EQ(f->attachment_indexes[0].name, "controllers/pan.v1.json");
  ASSERT_EQ(f->metadata_indexes.size(), 1u);
  EXPECT_EQ(f->metadata_indexes[0].name, "vireo");
}

// The file as a kill -9 would leave it, read while the recorder runs: the streamed reader gets
// every message recorded more than half a second (plus the scheduler's margin) before.
TEST(Recorder, AFileReadWhileRecordingHoldsAllButTheLastHalfSecond) {
  TempDir dir;
  const fs::path file = dir.path / "open.mcap";
  auto rec = open(file);
  ASSERT_TRUE(rec);
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::chrono::steady_clock::time_point> at;
  for (int i = 0; i < 150; ++i) {  // 100 Hz for 1.5 s
    rec->record("/vireo/tracking", tracking(i).stamp_ns, tracking(i));
    at.push_back(std::chrono::steady_clock::now());
    std::this_thread::sleep_until(start + (i + 1) * 10ms);
  }
  const auto read_at = std::chrono::steady_clock::now();
  const auto streamed = flightlog::read_streamed(read_bytes(file));
  int messages = 0;
  for (const auto& r : streamed.records) messages += std::holds_alternative<flightlog::Message>(r);
  int older = 0;  // recorded at least 0.5 s + 0.5 s of margin before the read
  for (const auto& t : at) older += read_at - t >= 1000ms;
  EXPECT_GE(older, 40);
  EXPECT_GE(messages, older) << "a crash now would lose more than the last half second";
  EXPECT_LE(messages, 150);
  rec->close();
}

TEST(Recorder, AFullQueueDropsAndCountsWithoutWaiting) {
  TempDir dir;
  RecorderOptions o;
  o.queue_capacity = 8;
  auto rec = open(dir.path / "full.mcap", o);
  ASSERT_TRUE(rec);
  constexpr int kMessages = 20000;
  for (int i = 0; i < kMessages; ++i) rec->record("/vireo/tracking", i + 1, tracking(i));
  rec->close();
  const RecorderStats s = rec->stats();
  EXPECT_GT(s.dropped_full, 0u);
  EXPECT_EQ(s.written + s.dropped_full, static_cast<std::uint64_t>(kMessages));
  const auto f = flightlog::read_indexed(read_bytes(dir.path / "full.mcap"));
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f->messages.size(), s.written);
}

// A disk that fills up: the file size limit (RLIMIT_FSIZE) stands in for it.
TEST(Recorder, AFullDiskStopsTheRecordingWithItsReasonAndRecordStillReturns) {
  TempDir dir;
  const fs::path file = dir.path / "disk.mcap";
  RecorderOptions o;
  o.max_unwritten = 50ms;  // several chunks reach the disk before it is full
  auto rec = open(file, o);
  ASSERT_TRUE(rec);
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 128 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  int i = 0;
  const auto give_up = std::chrono::steady_clock::now() + 20s;
  while (rec->stats().error.empty() && std::chrono::steady_clock::now() < give_up) {
    for (int k = 0; k < 100; ++k, ++i) rec->record("/vireo/tracking", i + 1, tracking(i));
    std::this_thread::sleep_for(5ms);
  }
  const std::string error = rec->stats().error;
  for (int k = 0; k < 100; ++k) rec->record("/vireo/tracking", 1, tracking(k));
  const RecorderStats s = rec->stats();
  rec->close();
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &old), 0);
  EXPECT_EQ(error, file.string() + ": recording stopped: File too large");
  EXPECT_GE(s.dropped_failed, 100u);
  // What reached the disk reads to its last complete record.
  const auto streamed = flightlog::read_streamed(read_bytes(file));
  EXPECT_TRUE(streamed.error.has_value());
  EXPECT_LE(streamed.complete_bytes, 128u * 1024);
  int messages = 0;
  for (const auto& r : streamed.records) messages += std::holds_alternative<flightlog::Message>(r);
  EXPECT_GT(messages, 0);
}

TEST(Recorder, ALogIsNeverOverwrittenAndErrorsNameThePath) {
  TempDir dir;
  const fs::path file = dir.path / "once.mcap";
  { std::ofstream(file) << "x"; }
  auto again = Recorder::open(file, {}, {});
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error(), file.string() + ": exists; a flight log is never overwritten");
  EXPECT_EQ(read_bytes(file).size(), 1u);
  const fs::path nowhere = dir.path / "no" / "such" / "folder" / "f.mcap";
  auto missing = Recorder::open(nowhere, {}, {});
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error(), nowhere.string() + ": cannot create: No such file or directory");
}

TEST(Recorder, ALogTimeOfZeroIsRefusedAndCounted) {
  TempDir dir;
  auto rec = open(dir.path / "t.mcap");
  ASSERT_TRUE(rec);
  rec->record("/vireo/tracking", 0, tracking(0));
  rec->record("/vireo/tracking", -5, tracking(0));
  rec->record("/vireo/tracking", 7, tracking(0));
  rec->attach("controllers/pan.v1.json", "application/json", 0, {1, 2});
  rec->close();
  EXPECT_EQ(rec->stats().dropped_bad_time, 3u);
  EXPECT_EQ(rec->stats().written, 1u);
  const auto f = flightlog::read_indexed(read_bytes(dir.path / "t.mcap"));
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_TRUE(f->attachment_indexes.empty());
}

// Events and images go on channels of their own schemas: "vireo.event" read back field for
// field, and foxglove.CompressedImage with the log time as its timestamp and the bytes exact.
TEST(Recorder, EventsAndImagesReadBackWithTheirSchemas) {
  TempDir dir;
  const fs::path file = dir.path / "events.mcap";
  auto rec = open(file);
  ASSERT_TRUE(rec);
  LogEvent selected;
  selected.kind = "template_selected";
  selected.text = "template selected on cam_track at 301,220 36x36";
  selected.camera = "cam_track";
  selected.frame_stamp_ns = 500'000'000;
  selected.x_px = 301;
  selected.y_px = 220;
  selected.width_px = selected.height_px = 36;
  selected.command_id = 7;
  selected.command = "select_template";
  selected.result = "applied";
  rec->record_event(1'234'567'891'000'000'000, selected);
  std::vector<std::uint8_t> jpeg(9'001);
  for (std::size_t i = 0; i < jpeg.size(); ++i) jpeg[i] = static_cast<std::uint8_t>(i * 7 + 3);
  rec->record_image("/thumbnail", 1'234'567'891'250'000'001, {"cam_omni", "jpeg", jpeg});
  rec->close();

  const auto f = flightlog::read_indexed(read_bytes(file));
  ASSERT_TRUE(f.ok()) << f.error().message;
  ASSERT_EQ(f->channels.size(), 2u);
  ASSERT_EQ(f->messages.size(), 2u);
  std::map<std::string, const flightlog::Message*> by_topic;
  for (const auto& m : f->messages) {
    for (const auto& c : f->channels) {
      if (c.id != m.channel_id) continue;
      by_topic[c.topic] = &m;
      EXPECT_EQ(f->schemas.at(c.schema_id - 1).name,
                c.topic == "/events" ? "vireo.event" : "foxglove.CompressedImage");
    }
  }
  ASSERT_TRUE(by_topic.count("/events") && by_topic.count("/thumbnail"));
  const auto* e = by_topic["/events"];
  const auto back =
      logjson::from_json<LogEvent>(logjson::Json::parse(e->data.begin(), e->data.end()));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(*back, selected);
  const auto* t = by_topic["/thumbnail"];
  const auto image = logjson::Json::parse(t->data.begin(), t->data.end());
  EXPECT_EQ(image["timestamp"]["sec"], 1'234'567'891);
  EXPECT_EQ(image["timestamp"]["nsec"], 250'000'001);
  EXPECT_EQ(image["frame_id"], "cam_omni");
  EXPECT_EQ(image["format"], "jpeg");
  std::vector<std::uint8_t> decoded;
  ASSERT_TRUE(base64_decode(image["data"].get<std::string>(), decoded));
  EXPECT_EQ(decoded, jpeg);
}

TEST(Base64, MatchesRfc4648AndRefusesWhatIsNotBase64) {
  const std::pair<std::string, std::string> vectors[] = {{"", ""},
                                                         {"f", "Zg=="},
                                                         {"fo", "Zm8="},
                                                         {"foo", "Zm9v"},
                                                         {"foob", "Zm9vYg=="},
                                                         {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, coded] : vectors) {
    EXPECT_EQ(base64_encode({plain.begin(), plain.end()}), coded);
    std::vector<std::uint8_t> back;
    ASSERT_TRUE(base64_decode(coded, back)) << coded;
    EXPECT_EQ(std::string(back.begin(), back.end()), plain);
  }
  std::vector<std::uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<std::uint8_t>(255 - i);
  std::vector<std::uint8_t> back;
  ASSERT_TRUE(base64_decode(base64_encode(all), back));
  EXPECT_EQ(back, all);
  for (const char* bad : {"Zg=", "Z===", "Zm=v", "Zg==Zg==", "Zm9*", "Zm9v\n"}) {
    EXPECT_FALSE(base64_decode(bad, back)) << bad;
  }
}

}  // namespace
}  // namespace vireo::recorder
