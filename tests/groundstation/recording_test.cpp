// The ground station's recording (issue 17): on at start into a dated file in the chosen folder,
// everything the link hands the console and the operator's commands with their outcomes on the
// black box's channels, the status-bar indicator, stop and start from the Recording menu
// (remembered), and --no-record.
#include <gtest/gtest.h>

#include <QDir>
#include <QImage>
#include <QLabel>

#include <fstream>
#include <iterator>
#include <map>

#include "app/main_window.h"
#include "flightlog/stream_reader.h"
#include "in_process_agent.h"
#include "link/command_report.h"
#include "logjson/logjson.h"
#include "recorder/log_records.h"
#include "recording/ground_recording.h"
#include "support/mcap_core.h"
#include "test_files.h"
#include "wait.h"

namespace vireo::gstest {
namespace {

using Status = gslink::CommandReport::Status;
using recorder::LogEvent;

struct Recorded {
  std::map<std::string, std::vector<flightlog::Message>> by_topic;
  std::map<std::string, std::string> schema_of_topic;
  std::vector<LogEvent> events;
  std::map<std::string, flightlog::StringMap> metadata;
  bool whole = false;
};

Recorded read_recording(const QString& file) {
  std::ifstream in(file.toStdString(), std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                        std::istreambuf_iterator<char>()};
  const auto f = flightlog::read_streamed(bytes);
  Recorded r;
  r.whole = !f.error;
  std::map<std::uint16_t, std::string> schema;
  std::map<std::uint16_t, std::pair<std::string, std::uint16_t>> channel;
  for (const auto& rec : f.records) {
    if (const auto* s = std::get_if<flightlog::Schema>(&rec)) schema[s->id] = s->name;
    if (const auto* c = std::get_if<flightlog::Channel>(&rec))
      channel[c->id] = {c->topic, c->schema_id};
    if (const auto* md = std::get_if<flightlog::Metadata>(&rec))
      r.metadata[md->name] = md->metadata;
    const auto* m = std::get_if<flightlog::Message>(&rec);
    if (!m) continue;
    const auto& [topic, schema_id] = channel.at(m->channel_id);
    r.by_topic[topic].push_back(*m);
    r.schema_of_topic[topic] = schema.at(schema_id);
    if (topic == recorder::kEventsTopic) {
      auto e = logjson::from_json<LogEvent>(logjson::Json::parse(m->data.begin(), m->data.end()));
      EXPECT_TRUE(e.ok()) << e.error();
      if (e.ok()) r.events.push_back(*e);
    }
  }
  return r;
}

std::vector<const LogEvent*> of_kind(const Recorded& r, const std::string& kind) {
  std::vector<const LogEvent*> out;
  for (const auto& e : r.events) {
    if (e.kind == kind) out.push_back(&e);
  }
  return out;
}

TEST(GroundRecording, RecordsWhatArrivesAndTheOperatorsCommandsIntoADatedFile) {
  TestFiles files;
  ASSERT_TRUE(files.ok()) << files.error().toStdString();
  InProcessAgentOptions options;
  options.thumbnails.rate_hz = 10;
  InProcessAgent agent(files.key(), 0, options);
  const QString folder = files.path("recordings");
  gsapp::MainWindow window;
  window.setRecording(true, folder);
  window.show();
  window.startup(QStringLiteral("127.0.0.1:%1").arg(agent.port()), files.keyFile());
  ASSERT_TRUE(window.recording()->isRecording());
  const QString file = window.recording()->file();
  EXPECT_TRUE(file.startsWith(folder + "/")) << file.toStdString();
  EXPECT_TRUE(file.endsWith(QStringLiteral("_groundstation_127.0.0.1_%1.mcap").arg(agent.port())))
      << file.toStdString();
  ASSERT_TRUE(
      wait_until([&] { return agent.thumbnailsSent() >= 5 && agent.statesSent() >= 20; }, 5000));
  // One command refused, one applied, as the operator sends them.
  protocol::SetThumbnails bad;
  bad.camera = "cam_x";
  window.requestThumbnails(bad);
  ASSERT_TRUE(
      wait_until([&] { return window.lastCommandReport().status == Status::rejected; }, 5000));
  protocol::SetThumbnails good;
  good.camera = "cam_left";
  good.rate_hz = 10;
  window.requestThumbnails(good);
  ASSERT_TRUE(
      wait_until([&] { return window.lastCommandReport().status == Status::applied; }, 5000));
  wait_until([] { return false; }, 1100);  // the indicator's one-second refresh
  EXPECT_TRUE(window.recordingLabel()->text().startsWith(QStringLiteral("\u25CF REC ")))
      << window.recordingLabel()->text().toStdString();
  // The in-process agent sends no RecordingStatus: the agent's indicator stays hidden.
  EXPECT_FALSE(window.agentLogLabel()->isVisible());
  window.stopRecording();
  EXPECT_FALSE(window.recording()->isRecording());
  EXPECT_TRUE(window.recordingLabel()->text().startsWith(QStringLiteral("not recording")));

  EXPECT_TRUE(test_support::McapCoreAccepts(file.toStdString()));
  const Recorded r = read_recording(file);
  ASSERT_TRUE(r.whole);
  EXPECT_EQ(r.schema_of_topic.at("/agent_health"), "vireo.agent_health");
  EXPECT_EQ(r.schema_of_topic.at("/vehicle_state"), "vireo.vehicle_state");
  EXPECT_EQ(r.schema_of_topic.at("/thumbnail"), "foxglove.CompressedImage");
  EXPECT_GE(r.by_topic.at("/vehicle_state").size(), 20u);
  // Every recorded state is exactly the one the agent sent (state_at(n), stamp n * 50 ms).
  for (const auto& m : r.by_topic.at("/vehicle_state")) {
    const auto v = logjson::from_json<protocol::VehicleState>(
        logjson::Json::parse(m.data.begin(), m.data.end()));
    ASSERT_TRUE(v.ok()) << v.error();
    EXPECT_EQ(*v, InProcessAgent::state_at(static_cast<std::uint64_t>(v->stamp_ns / 50'000'000)));
  }
  // A recorded thumbnail is a JPEG that decodes at the size the agent sent.
  const auto& t = r.by_topic.at("/thumbnail")[0];
  const auto image = logjson::Json::parse(t.data.begin(), t.data.end());
  std::vector<std::uint8_t> jpeg;
  ASSERT_TRUE(recorder::base64_decode(image["data"].get<std::string>(), jpeg));
  const QImage decoded = QImage::fromData(jpeg.data(), static_cast<int>(jpeg.size()), "JPEG");
  EXPECT_FALSE(decoded.isNull());
  EXPECT_EQ(image["frame_id"], "cam_omni");

  // Events: the start, the link's lines, the operator's connection, both commands with their
  // outcomes and the agent's reason, the stop.
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.front().kind, "start");
  EXPECT_EQ(r.events.back().kind, "stop");
  EXPECT_FALSE(of_kind(r, "link_event").empty());
  std::map<std::string, const LogEvent*> outcome;
  for (const LogEvent* e : of_kind(r, "command")) {
    EXPECT_EQ(e->command, "set_thumbnails");
    outcome[e->result] = e;
  }
  ASSERT_TRUE(outcome.count("sent") && outcome.count("rejected") && outcome.count("applied"));
  EXPECT_EQ(outcome["rejected"]->reason,
            "set_thumbnails: camera 'cam_x' unknown (cam_omni, cam_left)");
  EXPECT_EQ(r.metadata.at("vireo").at("program"), "vireo-groundstation");
  EXPECT_EQ(r.metadata.at("vireo").at("agent"),
            QStringLiteral("127.0.0.1:%1").arg(agent.port()).toStdString());

  // Stopping is remembered: the next start does not record until Recording > Record.
  gsapp::MainWindow again;
  again.setRecording(true, folder);
  again.startup(QStringLiteral("127.0.0.1:%1").arg(agent.port()), files.keyFile());
  EXPECT_FALSE(again.recording()->isRecording());
  again.startRecording();
  EXPECT_TRUE(again.recording()->isRecording());
  EXPECT_NE(again.recording()->file(), file);
  again.stopRecording();
}

TEST(GroundRecording, NoRecordStartsNothingAndABadFolderSaysWhy) {
  TestFiles files;
  ASSERT_TRUE(files.ok());
  gsapp::MainWindow window;
  window.setRecording(false, {});
  window.startup(QStringLiteral("127.0.0.1:47999"), files.keyFile());
  EXPECT_FALSE(window.recording()->isRecording());
  EXPECT_TRUE(window.recordingLabel()->text().startsWith(QStringLiteral("not recording")));
  QFile blocker(files.path("not-a-folder"));
  ASSERT_TRUE(blocker.open(QIODevice::WriteOnly));
  blocker.close();
  const QString error = window.recording()->start(files.path("not-a-folder") + "/logs");
  EXPECT_TRUE(error.startsWith(files.path("not-a-folder") + "/logs: cannot create the folder: "))
      << error.toStdString();
  EXPECT_FALSE(window.recording()->isRecording());
}

}  // namespace
}  // namespace vireo::gstest
