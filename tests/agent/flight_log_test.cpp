// The agent's black box (issue 17) on the real vireo-agent process: a flight's telemetry,
// thumbnails, events, controller files and metadata are in its log, on the documented channels
// and clock; a kill -9 at a random moment loses at most the last half second and the file still
// opens; a full disk stops the log with a warning while the flight goes on.
#include <gtest/gtest.h>

#include <signal.h>

#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>

#include "agent/live_agent.h"
#include "control/controller_set.h"
#include "flightlog/stream_reader.h"
#include "logjson/logjson.h"
#include "protocol/codec.h"
#include "protocol/thumbnail.h"
#include "recorder/log_records.h"
#include "support/mcap_core.h"

namespace vireo::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Status = protocol::CommandOutcome::Status;
using protocol::CommandKind;
using recorder::LogEvent;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// A log as the streamed reader gets it: whole or cut short.
struct Log {
  std::map<std::string, std::vector<flightlog::Message>> by_topic;
  std::map<std::string, std::string> schema_of_topic;
  std::vector<LogEvent> events;
  std::map<std::string, std::string> attachments;
  std::map<std::string, flightlog::StringMap> metadata;
  std::optional<flightlog::Error> error;
  std::uint64_t complete_bytes = 0, size = 0;

  std::int64_t offset_ns() const {
    return std::stoll(metadata.at("vireo.clock").at("log_time_offset_ns"));
  }
  std::vector<const LogEvent*> of_kind(const std::string& kind) const {
    std::vector<const LogEvent*> out;
    for (const LogEvent& e : events) {
      if (e.kind == kind) out.push_back(&e);
    }
    return out;
  }
};

Log read_log(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                        std::istreambuf_iterator<char>()};
  const auto f = flightlog::read_streamed(bytes);
  Log log;
  log.error = f.error;
  log.complete_bytes = f.complete_bytes;
  log.size = bytes.size();
  std::map<std::uint16_t, std::string> schema_name;
  std::map<std::uint16_t, std::pair<std::string, std::uint16_t>> channel;
  for (const auto& r : f.records) {
    if (const auto* s = std::get_if<flightlog::Schema>(&r)) schema_name[s->id] = s->name;
    if (const auto* c = std::get_if<flightlog::Channel>(&r)) {
      channel[c->id] = {c->topic, c->schema_id};
    }
    if (const auto* m = std::get_if<flightlog::Message>(&r)) {
      const auto& [topic, schema] = channel.at(m->channel_id);
      log.by_topic[topic].push_back(*m);
      log.schema_of_topic[topic] = schema_name.at(schema);
      if (topic == recorder::kEventsTopic) {
        auto e = logjson::from_json<LogEvent>(logjson::Json::parse(m->data.begin(), m->data.end()));
        EXPECT_TRUE(e.ok()) << e.error();
        if (e.ok()) log.events.push_back(*e);
      }
    }
    if (const auto* a = std::get_if<flightlog::Attachment>(&r)) {
      log.attachments[a->name] = std::string(a->data.begin(), a->data.end());
    }
    if (const auto* md = std::get_if<flightlog::Metadata>(&r))
      log.metadata[md->name] = md->metadata;
  }
  return log;
}

template <class T>
T decode(const flightlog::Message& m) {
  auto v = logjson::from_json<T>(logjson::Json::parse(m.data.begin(), m.data.end()));
  EXPECT_TRUE(v.ok()) << v.error();
  return v.ok() ? *v : T{};
}

class FlightLogTest : public LiveAgent {};

// One flight over the link with the operator's commands: every channel, event, controller
// file and metadata record the documentation lists is there, on the documented clock, and the
// independent reader accepts the file.
TEST_F(FlightLogTest, AFlightIsLoggedWithItsCommandsControllersAndMetadata) {
  const fs::path file = dir_ / "flight.mcap";
  start({"--source", "sim", "--scenario", "manual", "--log", file.string()});
  ASSERT_TRUE(gs_->wait_connected(5s)) << agent_->stderr_text();
  ASSERT_TRUE(gs_->wait_health(
      0, [](const auto& h) { return !h.cameras.empty(); }, 10s))
      << agent_->stderr_text();
  // Select on the frame 0.5 s into the flight, where the mark is known to be (the scripted
  // selection's box), as soon as the ground station has seen it: the agent keeps 1.5 s of
  // tracking frames for a selection.
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  bool seen = false;
  while (!seen && std::chrono::steady_clock::now() < deadline) {
    for (const auto& bytes : gs_->thumbnails()) {
      const auto t = protocol::decode_thumbnail(bytes);
      seen = seen || (t.ok() && t->info.stamp_ns >= 600'000'000);
    }
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_TRUE(seen) << agent_->stderr_text();
  const std::int64_t frame_ns = 500'000'000;
  protocol::SelectTemplate sel{"cam_track", 0, frame_ns, 301, 220, 36, 36};
  const auto selected =
      gs_->command(CommandKind::select_template, protocol::encode_struct(sel), 3s);
  ASSERT_TRUE(selected && selected->status == Status::applied)
      << (selected ? selected->reason : "no answer");
  protocol::SetHealthRate too_fast{99};
  const auto refused =
      gs_->command(CommandKind::set_health_rate, protocol::encode_struct(too_fast), 3s);
  ASSERT_TRUE(refused && refused->status == Status::rejected);
  // A new pan controller, as the tuner sends it.
  std::string pan = read_text(fs::path(VIREO_CONTROLLERS_DIR) / "pan.json");
  pan.replace(pan.find("\"version\": 1"), 12, "\"version\": 2");
  const auto id = gs_->send_transfer(protocol::ContentKind::controller_json,
                                     std::vector<std::uint8_t>(pan.begin(), pan.end()));
  const auto sha = control::sha256(pan);
  protocol::SetController sc{"pan", id, std::vector<std::uint8_t>(sha.begin(), sha.end())};
  const auto installed = gs_->command(CommandKind::set_controller, protocol::encode_struct(sc), 3s);
  ASSERT_TRUE(installed && installed->status == Status::applied);
  std::this_thread::sleep_for(1000ms);
  const auto released = gs_->command(CommandKind::release_template, {}, 3s);
  ASSERT_TRUE(released && released->status == Status::applied)
      << (released ? released->reason : "no answer")
      << "; select: " << (selected ? selected->reason : "no answer") << "\n"
      << agent_->stderr_text();
  std::this_thread::sleep_for(300ms);
  agent_->send_signal(SIGTERM);
  ASSERT_EQ(agent_->wait_exit(10s), 0) << agent_->stderr_text();

  EXPECT_TRUE(test_support::McapCoreAccepts(file));
  const Log log = read_log(file);
  ASSERT_FALSE(log.error) << log.error->message;

  // The channels and their schemas.
  const std::map<std::string, std::string> expected{
      {"/vehicle_state", "vireo.vehicle_state"},
      {"/tracking_state", "vireo.tracking_state"},
      {"/attitude_estimate", "vireo.attitude_estimate"},
      {"/stereo_estimate", "vireo.stereo_estimate"},
      {"/agent_health", "vireo.agent_health"},
      {"/thumbnail", "foxglove.CompressedImage"},
      {"/events", "vireo.event"}};
  for (const auto& [topic, schema] : expected) {
    ASSERT_TRUE(log.schema_of_topic.count(topic)) << topic;
    EXPECT_EQ(log.schema_of_topic.at(topic), schema);
  }

  // The clock: log time = source stamp + the recorded offset, on the Unix epoch.
  const std::int64_t offset = log.offset_ns();
  EXPECT_GT(offset, wall_ns() - 60'000'000'000);
  for (const auto& m : log.by_topic.at("/tracking_state")) {
    EXPECT_EQ(static_cast<std::int64_t>(m.log_time_ns) - offset,
              decode<protocol::TrackingState>(m).stamp_ns);
  }
  // The vehicle state at the simulator's onboard rate, not the link's 20 Hz.
  const auto& states = log.by_topic.at("/vehicle_state");
  const double span_s =
      static_cast<double>(states.back().log_time_ns - states.front().log_time_ns) / 1e9;
  const double rate_hz = static_cast<double>(states.size() - 1) / span_s;
  EXPECT_GT(rate_hz, 40.0) << states.size() << " states over " << span_s << " s";
  EXPECT_EQ(decode<protocol::VehicleState>(states.back()).onboard.valid, 1);

  // Events: start, source, commands with their outcomes and reasons, the selection with its
  // frame and box, the controllers with their files, stop.
  ASSERT_EQ(log.of_kind("start").size(), 1u);
  ASSERT_EQ(log.of_kind("source_opened").size(), 1u);
  EXPECT_NE(log.of_kind("source_opened")[0]->text.find("cam_track"), std::string::npos);
  const auto sel_events = log.of_kind("template_selected");
  ASSERT_EQ(sel_events.size(), 1u);
  EXPECT_EQ(sel_events[0]->camera, "cam_track");
  EXPECT_EQ(sel_events[0]->frame_stamp_ns, frame_ns);
  EXPECT_EQ(sel_events[0]->x_px, 301);
  EXPECT_EQ(sel_events[0]->width_px, 36);
  EXPECT_EQ(log.of_kind("template_released").size(), 1u);
  const auto commands = log.of_kind("command");
  ASSERT_EQ(commands.size(), 2u);  // set_health_rate (refused), set_controller
  EXPECT_EQ(commands[0]->command, "set_health_rate");
  EXPECT_EQ(commands[0]->result, "rejected");
  EXPECT_EQ(commands[0]->reason, refused->reason);
  EXPECT_EQ(commands[1]->command, "set_controller");
  EXPECT_EQ(commands[1]->result, "applied");
  const auto controllers = log.of_kind("controller_installed");
  ASSERT_EQ(controllers.size(), 4u);  // three at start, then pan version 2
  EXPECT_EQ(controllers[3]->slot, "pan");
  EXPECT_EQ(controllers[3]->version, 2u);
  EXPECT_EQ(controllers[3]->sha256, control::hex(sha));
  EXPECT_EQ(log.attachments.at(controllers[3]->attachment), pan);
  EXPECT_EQ(log.attachments.at("controllers/pan.v1.json"),
            read_text(fs::path(VIREO_CONTROLLERS_DIR) / "pan.json"));
  EXPECT_EQ(log.attachments.size(), 4u);
  EXPECT_EQ(log.of_kind("link_regained").size(), 1u);
  ASSERT_EQ(log.of_kind("stop").size(), 1u);
  EXPECT_EQ(log.of_kind("stop")[0]->text, "stopping on SIGTERM");
  EXPECT_EQ(log.events.back().kind, "stop");

  // Metadata: who flew what, never the key.
  const auto& meta = log.metadata.at("vireo");
  EXPECT_EQ(meta.at("agent_version"), VIREO_VERSION);
  EXPECT_EQ(meta.at("source"), "sim");
  EXPECT_EQ(meta.at("scenario"), "manual");
  EXPECT_EQ(meta.at("key_id").size(), 16u);
  EXPECT_EQ(meta.at("log_thumbnails"), "as streamed");
  std::string key_hex;
  for (std::uint8_t b : key_)
    key_hex += "0123456789abcdef"[b >> 4], key_hex += "0123456789abcdef"[b & 15];
  for (const auto& [name, md] : log.metadata) {
    for (const auto& [k, v] : md) EXPECT_EQ(v.find(key_hex), std::string::npos) << name << "." << k;
  }
  const auto& source = log.metadata.at("vireo.source");
  for (const char* cam : {"cam_omni", "cam_left", "cam_right", "cam_track"}) {
    ASSERT_TRUE(source.count(std::string("sensor.") + cam + ".yaml")) << cam;
  }
  // The log's own counters, sent with health (and logged), and the link's counters in health.
  const auto status =
      decode<protocol::RecordingStatus>(log.by_topic.at("/recording_status").back());
  EXPECT_EQ(status.state, 1);
  EXPECT_EQ(status.file, file.string());
  EXPECT_EQ(status.dropped, 0u);
  EXPECT_GT(status.messages, 100u);
  const auto health = decode<protocol::AgentHealth>(log.by_topic.at("/agent_health").back());
  EXPECT_GT(health.link.received, 10u);
  EXPECT_EQ(health.commands_applied, 3u);  // select, set_controller, release; not the refused one
}

// A /thumbnail message's picture, decoded by OpenCV from the CompressedImage's base64 data.
cv::Mat thumbnail_image(const flightlog::Message& m) {
  const auto j = logjson::Json::parse(m.data.begin(), m.data.end());
  EXPECT_EQ(j.at("format"), "jpeg");
  std::vector<std::uint8_t> jpeg;
  EXPECT_TRUE(recorder::base64_decode(j.at("data").get<std::string>(), jpeg));
  return cv::imdecode(jpeg, cv::IMREAD_UNCHANGED);
}

// --log-thumbnails 2:160: the log has its own thumbnails of the streamed camera, 2 per second of
// wall time at 160 px, while the link still gets the default 10 per second at 320 px.
TEST_F(FlightLogTest, TheLogHasItsOwnThumbnailRateAndSize) {
  const fs::path file = dir_ / "thumbnails.mcap";
  start({"--source", "sim", "--scenario", "manual", "--log", file.string(), "--log-thumbnails",
         "2:160"});
  ASSERT_TRUE(gs_->wait_connected(5s)) << agent_->stderr_text();
  ASSERT_TRUE(agent_->wait_for_stderr("source sim:manual", 20s)) << agent_->stderr_text();
  const std::int64_t from_ns = wall_ns();
  std::this_thread::sleep_for(4s);
  agent_->send_signal(SIGTERM);
  ASSERT_EQ(agent_->wait_exit(10s), 0) << agent_->stderr_text();
  const double run_s = static_cast<double>(wall_ns() - from_ns) / 1e9;

  EXPECT_TRUE(test_support::McapCoreAccepts(file));
  const Log log = read_log(file);
  ASSERT_FALSE(log.error) << log.error->message;
  EXPECT_EQ(log.metadata.at("vireo").at("log_thumbnails"), "2 Hz, 160 px, quality 70");
  const auto& logged = log.by_topic.at("/thumbnail");
  // The first is due at the first omni frame, then one each 0.5 s of wall time.
  std::printf("%zu thumbnails in the log over %.2f s of wall time\n", logged.size(), run_s);
  EXPECT_GE(static_cast<double>(logged.size()), 2 * run_s - 1.5);
  EXPECT_LE(static_cast<double>(logged.size()), 2 * run_s + 1.5);
  for (const auto& m : logged) {
    const cv::Mat image = thumbnail_image(m);
    ASSERT_FALSE(image.empty());
    EXPECT_EQ(image.cols, 160);
    EXPECT_EQ(image.rows, 120);  // cam_omni's 4:3
    EXPECT_EQ(logjson::Json::parse(m.data.begin(), m.data.end()).at("frame_id"), "cam_omni");
  }
  // The link's stream as before: 10 per second of source (here wall) time, 320 px wide.
  const auto streamed = gs_->thumbnails();
  ASSERT_GT(streamed.size(), 20u);
  std::int64_t first_ns = -1, last_ns = -1;
  for (const auto& bytes : streamed) {
    const auto t = protocol::decode_thumbnail(bytes);
    ASSERT_TRUE(t.ok());
    EXPECT_EQ(t->info.width, 320);
    EXPECT_EQ(t->info.camera, "cam_omni");
    if (first_ns < 0) first_ns = t->info.stamp_ns;
    last_ns = t->info.stamp_ns;
  }
  const double stream_hz =
      static_cast<double>(streamed.size() - 1) / (static_cast<double>(last_ns - first_ns) / 1e9);
  std::printf("%zu thumbnails streamed, %.2f Hz\n", streamed.size(), stream_hz);
  EXPECT_NEAR(stream_hz, 10.0, 1.0);
}

// --log-thumbnails 0: no thumbnails in the log; the link's are not logged either.
TEST(FlightLogThumbnails, ZeroMeansNoThumbnailsInTheLog) {
  TempDir dir;
  const fs::path file = dir / "none.mcap";
  const auto r = run_agent({"--source", "sim", "--scenario", "manual", "--no-link", "--duration",
                            "2", "--log", file.string(), "--log-thumbnails", "0"},
                           60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(test_support::McapCoreAccepts(file));
  const Log log = read_log(file);
  ASSERT_FALSE(log.error) << log.error->message;
  EXPECT_EQ(log.by_topic.count("/thumbnail"), 0u);
  EXPECT_EQ(log.schema_of_topic.count("/thumbnail"), 0u);
  EXPECT_GT(log.by_topic.at("/attitude_estimate").size(), 20u);  // the omni frames were there
  EXPECT_EQ(log.metadata.at("vireo").at("log_thumbnails"), "none");
}

// --select logged like an operator's selection: one template_selected event with the box, on
// the first frame 0.5 s after the first (lock-step, so every frame is tracked and logged).
TEST(FlightLogSelect, AScriptedSelectionIsATemplateSelectedEvent) {
  TempDir dir;
  const fs::path file = dir / "select.mcap";
  const auto r = run_agent(
      {"--source", "sim", "--scenario", "hover-static-target", "--no-link", "--speed", "max",
       "--duration", "2", "--select", "cam_track:301,220,36,36@0.5", "--log", file.string()},
      120s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(test_support::McapCoreAccepts(file));
  const Log log = read_log(file);
  ASSERT_FALSE(log.error) << log.error->message;
  const auto& states = log.by_topic.at("/tracking_state");
  ASSERT_GT(states.size(), 30u);
  const std::int64_t first_ns = decode<protocol::TrackingState>(states.front()).stamp_ns;
  std::int64_t expected_ns = -1;
  for (const auto& m : states) {
    const std::int64_t stamp = decode<protocol::TrackingState>(m).stamp_ns;
    if (stamp - first_ns >= 500'000'000) {
      expected_ns = stamp;
      break;
    }
  }
  const auto selected = log.of_kind("template_selected");
  ASSERT_EQ(selected.size(), 1u);
  const LogEvent& e = *selected[0];
  EXPECT_EQ(e.camera, "cam_track");
  EXPECT_EQ(e.frame_stamp_ns, expected_ns);
  std::printf("selected on the frame %.4f s after the first\n",
              static_cast<double>(e.frame_stamp_ns - first_ns) / 1e9);
  EXPECT_LT(e.frame_stamp_ns - first_ns, 500'000'000 + 1'000'000'000 / 30);
  EXPECT_EQ(e.x_px, 301);
  EXPECT_EQ(e.y_px, 220);
  EXPECT_EQ(e.width_px, 36);
  EXPECT_EQ(e.height_px, 36);
  EXPECT_EQ(e.command_id, 0u);
  EXPECT_EQ(e.result, "applied");
  EXPECT_EQ(e.reason, "");
  EXPECT_EQ(e.text, "scripted by --select");
  EXPECT_EQ(log.of_kind("command").size(), 0u);
  // From that frame on the target is tracked.
  for (const auto& m : states) {
    const auto ts = decode<protocol::TrackingState>(m);
    EXPECT_EQ(ts.state != 0, ts.stamp_ns >= expected_ns) << ts.stamp_ns;
  }
}

// kill -9 at a random moment, several times: the file opens and every channel's messages run
// without a gap. The bound itself is measured where log time is the wall clock (--source none,
// health at 50 Hz): the newest message is at most half a second (plus the scheduler's margin)
// older than the kill. With the simulator log time is source time, which a slow (sanitizer)
// build lets fall behind the wall; those runs check the file and print their loss.
TEST(FlightLogCrash, AKill9LosesAtMostTheLastHalfSecond) {
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> after_ms(1200, 3500);
  TempDir dir;
  double worst_wall_loss_s = 0;
  for (int run = 0; run < 5; ++run) {
    const bool sim = run >= 3;
    const fs::path file = dir / ("crash" + std::to_string(run) + ".mcap");
    std::vector<std::string> args{"--no-link", "--health-rate", "50", "--log", file.string()};
    if (sim) args.insert(args.end(), {"--source", "sim", "--scenario", "manual"});
    AgentProcess agent(args);
    ASSERT_TRUE(agent.wait_for_stderr(sim ? "source sim:manual" : "flight log:", 20s))
        << agent.stderr_text();
    std::this_thread::sleep_for(std::chrono::milliseconds(after_ms(rng)));
    const std::int64_t killed_ns = wall_ns();
    agent.send_signal(SIGKILL);
    ASSERT_TRUE(agent.wait_exit(5s));

    const Log log = read_log(file);
    ASSERT_TRUE(log.error) << "a killed agent's log has no footer";
    EXPECT_GT(log.complete_bytes, 0u);
    EXPECT_EQ(log.of_kind("start").size(), 1u);
    for (const auto& [topic, messages] : log.by_topic) {
      for (std::size_t k = 0; k < messages.size(); ++k) {
        ASSERT_EQ(messages[k].sequence, k) << topic << ": a message is missing";
      }
    }
    const auto& newest = log.by_topic.at(sim ? "/vehicle_state" : "/agent_health");
    ASSERT_GT(newest.size(), 10u);
    const double loss_s =
        static_cast<double>(killed_ns - static_cast<std::int64_t>(newest.back().log_time_ns)) / 1e9;
    std::printf("run %d (%s): killed %.3f s after the newest message in the file\n", run,
                sim ? "sim, source time" : "none, wall time", loss_s);
    if (!sim) {
      worst_wall_loss_s = std::max(worst_wall_loss_s, loss_s);
      EXPECT_LT(loss_s, 0.5 + 0.15) << "run " << run;
    }
  }
  std::printf("worst loss over the wall-clock kills: %.3f s\n", worst_wall_loss_s);
}

// A full disk (a file size limit) stops the log with the reason on the console while the
// flight goes on to its end; what reached the disk reads to its last complete chunk.
TEST(FlightLogCrash, AFullDiskStopsTheLogWhileTheFlightGoesOn) {
  TempDir dir;
  const fs::path file = dir / "full.mcap";
  SpawnOptions limited;
  limited.file_size_limit_bytes = 300'000;
  const auto r = run_agent({"--source", "sim", "--scenario", "manual", "--no-link", "--duration",
                            "4", "--log", file.string()},
                           60s, limited);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + file.string() +
                       ": recording stopped: File too large; the "
                       "flight goes on without a log"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("duration reached"), std::string::npos) << r.err;
  const Log log = read_log(file);
  ASSERT_TRUE(log.error);
  EXPECT_LE(log.size, 300'000u);
  EXPECT_GT(log.by_topic.at("/vehicle_state").size(), 10u);
}

}  // namespace
}  // namespace vireo::testing
