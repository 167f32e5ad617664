// Reading flight logs back (vireo::logread): what the real recorder wrote is what info counts,
// export prints (exact numbers, units in the column names), events lists and thumbnails
// extracts; check passes a good file and names each problem of a damaged one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include "csv_reader.h"
#include "flightlog/stream_reader.h"
#include "flightlog/writer.h"
#include "log_fixture.h"
#include "logjson/logjson.h"
#include "logread/check.h"
#include "logread/csv_export.h"
#include "logread/events.h"
#include "logread/log.h"
#include "logread/report.h"
#include "logread/summary.h"
#include "support/mcap_core.h"

namespace vireo::logread {
namespace {

using namespace logtest;

struct Fixture {
  TempDir dir;
  fs::path file = dir.path / "flight.mcap";
  Written written = write_log(file);
  std::vector<std::uint8_t> bytes = read_bytes(file);
  Log log() const {
    auto l = Log::open(file.string(), bytes);
    EXPECT_TRUE(l.ok()) << l.error();
    return std::move(*l);
  }
};

std::string export_text(const Log& log, std::string_view topic) {
  std::string out;
  auto r = export_csv(log, topic, [&](std::string_view s) { out += s; });
  EXPECT_TRUE(r.ok()) << r.error();
  if (r.ok()) {
    EXPECT_TRUE(r->problems.empty());
  }
  return out;
}

std::map<std::string, std::size_t> columns(const CsvRow& header) {
  std::map<std::string, std::size_t> out;
  for (std::size_t i = 0; i < header.size(); ++i) out[header[i].text] = i;
  return out;
}

// The float the cell's text reads back to; NaN for an empty cell.
float as_float(const CsvField& f) {
  return f.text.empty() ? std::nanf("") : std::strtof(f.text.c_str(), nullptr);
}

bool same_float(float a, float b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

TEST(LogSummary, CountsRatesAndSpanAreWhatWasWritten) {
  Fixture f;
  const Log log = f.log();
  EXPECT_FALSE(log.recovery());
  const Summary s = summarize(log);
  std::map<std::string, ChannelSummary> by_topic;
  for (const auto& c : s.channels) by_topic[c.topic] = c;
  ASSERT_EQ(by_topic.size(), 5u);
  const auto& v = by_topic["/vehicle_state"];
  EXPECT_EQ(v.schema, "vireo.vehicle_state");
  EXPECT_EQ(v.count, 500u);
  EXPECT_EQ(v.first_ns, static_cast<std::uint64_t>(vehicle_time(0)));
  EXPECT_EQ(v.last_ns, static_cast<std::uint64_t>(vehicle_time(499)));
  EXPECT_DOUBLE_EQ(v.rate_hz, 499 * 1e9 / (499 * 20'000'000.0));
  const auto& t = by_topic["/tracking_state"];
  EXPECT_EQ(t.count, 300u);
  EXPECT_NEAR(t.rate_hz, 30.0, 0.01);
  EXPECT_EQ(by_topic["/agent_health"].count, 10u);
  EXPECT_EQ(by_topic["/events"].count, 4u);
  EXPECT_EQ(by_topic["/events"].schema, "vireo.event");
  EXPECT_EQ(by_topic["/thumbnail"].count, 20u);
  EXPECT_EQ(by_topic["/thumbnail"].schema, "foxglove.CompressedImage");
  EXPECT_EQ(s.start_ns, static_cast<std::uint64_t>(kStartNs));  // vehicle_time(0)
  EXPECT_EQ(s.end_ns, static_cast<std::uint64_t>(vehicle_time(499)));
  EXPECT_EQ(s.messages, 500u + 300 + 10 + 4 + 20);
  EXPECT_TRUE(s.problems.empty());

  ASSERT_EQ(log.attachments().size(), 1u);
  EXPECT_EQ(log.attachments()[0].size_bytes, f.written.controller.size());
  ASSERT_EQ(log.metadata().size(), 1u);
  EXPECT_EQ(log.metadata()[0].metadata.at("seed"), "7");

  const std::string text = info_text(log, s, read_events(log));
  EXPECT_NE(text.find("start: 2025-12-22T00:00:00.000000000Z"), std::string::npos) << text;
  EXPECT_NE(text.find("duration: 9.980 s"), std::string::npos) << text;
  EXPECT_NE(text.find("events: 4 (controller_installed 1, start 1, stop 1, template_selected 1)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\n  pan      v3            " + std::to_string(f.written.controller.size()) +
                      " B  controllers/pan.v3.json\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  sensor.cam_track.yaml:\n      width: 640\n      height: 480\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("crashed"), std::string::npos);
}

TEST(LogExport, VehicleStateReadsBackExactlyWithUnitsInTheNames) {
  Fixture f;
  const auto rows = parse_csv(export_text(f.log(), "/vehicle_state"));
  ASSERT_EQ(rows.size(), 1u + 500);
  const auto col = columns(rows[0]);
  EXPECT_EQ(rows[0][0].text, "log_time_ns");
  for (const char* name : {"stamp_ns", "onboard.valid", "onboard.roll_rad", "onboard.vn_mps",
                           "truth.down_m", "pantilt_valid", "pan_rad", "pan_cmd", "tilt_cmd"}) {
    EXPECT_TRUE(col.contains(name)) << name;
  }
  EXPECT_EQ(rows[0].size(), 1u + 1 + 2 * 10 + 5);  // every leaf once
  for (std::size_t i = 0; i < 500; ++i) {
    const auto& row = rows[i + 1];
    const auto& v = f.written.vehicle[i];
    EXPECT_EQ(row[0].text, std::to_string(v.stamp_ns));
    EXPECT_EQ(row[col.at("stamp_ns")].text, std::to_string(v.stamp_ns));
    EXPECT_TRUE(same_float(as_float(row[col.at("onboard.roll_rad")]), v.onboard.roll_rad));
    EXPECT_TRUE(same_float(as_float(row[col.at("onboard.yaw_rad")]), v.onboard.yaw_rad)) << i;
    EXPECT_TRUE(same_float(as_float(row[col.at("onboard.north_m")]), v.onboard.north_m));
    EXPECT_TRUE(same_float(as_float(row[col.at("onboard.pitch_rad")]), v.onboard.pitch_rad));
    EXPECT_TRUE(same_float(as_float(row[col.at("truth.down_m")]), v.truth.down_m));
    EXPECT_TRUE(same_float(as_float(row[col.at("pan_rad")]), v.pan_rad));
    // The text is the JSON's own: the shortest that reads back.
    EXPECT_EQ(row[col.at("onboard.pitch_rad")].text,
              logjson::to_json(v).at("onboard").at("pitch_rad").dump());
  }
  EXPECT_EQ(rows[8][col.at("onboard.yaw_rad")].text, "");  // NaN (null) -> empty cell
  EXPECT_EQ(rows[1][col.at("pan_cmd")].text, "127.5");
}

TEST(LogExport, StringsAreQuotedAndArraysSpanTheLongest) {
  Fixture f;
  const auto rows = parse_csv(export_text(f.log(), "/tracking_state"));
  ASSERT_EQ(rows.size(), 1u + 300);
  const auto col = columns(rows[0]);
  for (const char* name : {"u_px", "v_px", "derr_u_px_px_per_frame", "pan_move_cnt",
                           "heading_change_rad", "reason", "pan_rules[0]", "pan_rules[2]"}) {
    EXPECT_TRUE(col.contains(name)) << name;
  }
  EXPECT_FALSE(col.contains("pan_rules[3]"));   // the longest list has 3 entries
  EXPECT_FALSE(col.contains("tilt_rules[0]"));  // always empty
  for (std::size_t i = 0; i < 300; ++i) {
    const auto& row = rows[i + 1];
    const auto& t = f.written.tracking[i];
    EXPECT_TRUE(same_float(as_float(row[col.at("u_px")]), t.u_px));
    EXPECT_EQ(row[col.at("reason")].text, t.reason);
    EXPECT_TRUE(row[col.at("reason")].quoted);
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string cell = row[col.at("pan_rules[" + std::to_string(k) + "]")].text;
      EXPECT_EQ(cell, k < t.pan_rules.size() ? std::to_string(t.pan_rules[k]) : "");
    }
  }
}

TEST(LogExport, NestedListsOfObjectsAndUnitSuffixes) {
  Fixture f;
  const auto rows = parse_csv(export_text(f.log(), "/agent_health"));
  ASSERT_EQ(rows.size(), 1u + 10);
  const auto col = columns(rows[0]);
  for (const char* name : {"uptime_ms", "cpu_load_pct", "rss_bytes_B", "health_rate_hz",
                           "loops[0].name", "loops[2].rate_hz", "loops[2].period_max_ms",
                           "link.loss_pct", "link.rtt_ms", "thumbnails.max_width_px"}) {
    EXPECT_TRUE(col.contains(name)) << name;
  }
  EXPECT_FALSE(col.contains("loops[3].name"));
  EXPECT_EQ(rows[3][col.at("loops[2].name")].text, "loop2");
  EXPECT_EQ(rows[3][col.at("loops[2].rate_hz")].text, "32.0");
  EXPECT_EQ(rows[1][col.at("loops[1].name")].text, "");
  EXPECT_EQ(rows[10][col.at("uptime_ms")].text, "9000");
}

TEST(LogExport, UnknownChannelNamesTheChannels) {
  Fixture f;
  auto r = export_csv(f.log(), "/nope", [](std::string_view) {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("no channel '/nope'"), std::string::npos);
  EXPECT_NE(r.error().find("/vehicle_state"), std::string::npos);
}

TEST(Columns, UnitsFromDescriptions) {
  EXPECT_EQ(unit_of("target centre [px]"), "px");
  EXPECT_EQ(unit_of("load [%]"), "pct");
  EXPECT_EQ(unit_of("velocity north [m/s]"), "mps");
  EXPECT_EQ(unit_of("change [px/frame]"), "px_per_frame");
  EXPECT_EQ(unit_of("no unit"), "");
  EXPECT_EQ(with_unit("u_px", "px"), "u_px");
  EXPECT_EQ(with_unit("uptime", "ms"), "uptime_ms");
  EXPECT_EQ(with_unit("rate_hz", "Hz"), "rate_hz");
  EXPECT_EQ(with_unit("rss_bytes", "B"), "rss_bytes_B");
}

TEST(LogEvents, ListsEveryEventWithItsFields) {
  Fixture f;
  const Log log = f.log();
  const Events ev = read_events(log);
  EXPECT_TRUE(ev.problems.empty());
  ASSERT_EQ(ev.events.size(), f.written.events.size());
  for (std::size_t i = 0; i < ev.events.size(); ++i) {
    EXPECT_EQ(ev.events[i].log_time_ns, static_cast<std::uint64_t>(f.written.events[i].first));
    EXPECT_EQ(ev.events[i].kind, f.written.events[i].second.kind);
    EXPECT_EQ(ev.events[i].text, f.written.events[i].second.text);
  }
  const std::string line = event_line(ev.events[1], summarize(log).start_ns);
  EXPECT_EQ(line,
            "     1.500 s  2025-12-22T00:00:01.500000000Z  template_selected  camera=cam_track  "
            "frame_stamp_ns=1766361601400000000  x_px=100.5  y_px=80.0  width_px=40.0  "
            "height_px=30.0");
  EXPECT_EQ(event_line(ev.events[2], summarize(log).start_ns),
            "     2.000 s  2025-12-22T00:00:02.000000000Z  controller_installed  slot=pan  "
            "version=3  sha256=ab12  attachment=controllers/pan.v3.json");
}

TEST(LogThumbnails, EveryImageByteExact) {
  Fixture f;
  std::vector<Image> images;
  const auto problems = for_each_image(f.log(), [&](Image&& i) { images.push_back(std::move(i)); });
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(images.size(), f.written.images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    EXPECT_EQ(images[i].topic, "/thumbnail");
    EXPECT_EQ(images[i].log_time_ns, static_cast<std::uint64_t>(f.written.images[i].first));
    EXPECT_EQ(images[i].format, "jpeg");
    EXPECT_EQ(images[i].data, f.written.images[i].second.data);
  }
}

TEST(LogCheck, PassesAGoodFile) {
  Fixture f;
  const CheckReport r = check_log(f.file.string(), f.bytes);
  EXPECT_TRUE(r.problems.empty()) << r.problems.front();
  EXPECT_EQ(r.messages, 834u);
  EXPECT_EQ(r.channels, 5u);
  // The independent reader agrees.
  EXPECT_TRUE(test_support::McapCoreAccepts(f.file));
}

TEST(LogCheck, AFlippedByteIsNamedByEveryCheckThatSeesIt) {
  Fixture f;
  // A byte in the middle of the first chunk's compressed records.
  auto summary = flightlog::read_summary(f.bytes);
  ASSERT_TRUE(summary.ok());
  const auto& chunk = summary->chunk_indexes.front();
  auto bad = f.bytes;
  bad[chunk.chunk_start_offset + chunk.chunk_length / 2] ^= 0x10;
  const CheckReport r = check_log("bad.mcap", bad);
  ASSERT_GE(r.problems.size(), 3u);
  auto has = [&](std::string_view what) {
    return std::any_of(r.problems.begin(), r.problems.end(),
                       [&](const std::string& p) { return p.find(what) != std::string::npos; });
  };
  EXPECT_TRUE(has("bad.mcap: streamed reader: offset " + std::to_string(chunk.chunk_start_offset)));
  EXPECT_TRUE(has("bad.mcap: indexed reader: "));
  EXPECT_TRUE(has("data_section_crc"));
  EXPECT_TRUE(has("Statistics record says 834 messages, the chunks hold"));
  for (const auto& p : r.problems) EXPECT_EQ(p.rfind("bad.mcap: ", 0), 0u) << p;
}

TEST(LogCheck, ATruncatedFileIsCrashedAndRecoversWhatTheStreamedReaderReads) {
  Fixture f;
  auto cut = f.bytes;
  cut.resize(cut.size() * 2 / 3);
  const flightlog::StreamedFile streamed = flightlog::read_streamed(cut);
  std::uint64_t streamed_messages = 0;
  for (const auto& r : streamed.records) {
    streamed_messages += std::holds_alternative<flightlog::Message>(r);
  }
  ASSERT_GT(streamed_messages, 0u);
  auto log = Log::open("cut.mcap", cut);
  ASSERT_TRUE(log.ok()) << log.error();
  ASSERT_TRUE(log->recovery());
  EXPECT_EQ(log->recovery()->messages, streamed_messages);
  EXPECT_EQ(log->recovery()->complete_bytes, streamed.complete_bytes);
  const Summary s = summarize(*log);
  EXPECT_EQ(s.messages, streamed_messages);
  const std::string text = info_text(*log, s, read_events(*log));
  EXPECT_NE(text.find("crashed or cut short: recovered " + std::to_string(streamed_messages) +
                      " messages, " + std::to_string(streamed.complete_bytes) + " of " +
                      std::to_string(cut.size()) + " bytes; reader: offset " +
                      std::to_string(streamed.complete_bytes)),
            std::string::npos)
      << text;
  const CheckReport r = check_log("cut.mcap", cut);
  ASSERT_EQ(r.problems.size(), 1u) << r.problems.back();
  EXPECT_EQ(r.problems[0], "cut.mcap: " + recovery_line(*log));
  EXPECT_EQ(r.messages, streamed_messages);
}

TEST(LogCheck, MessagesThatBreakTheirSchemaAreEachNamed) {
  flightlog::Bytes file;
  flightlog::Writer w(flightlog::vector_sink(file), {.profile = "vireo"});
  const std::string schema = logjson::dump(
      logjson::json_schema<protocol::StereoEstimate>("vireo.stereo_estimate", "test"));
  const auto sid =
      w.add_schema("vireo.stereo_estimate", "jsonschema", {schema.begin(), schema.end()});
  const auto cid = w.add_channel("/stereo_estimate", "json", sid);
  auto message = [&](std::uint32_t seq, std::uint64_t t, const std::string& json) {
    w.write_message({cid, seq, t, t, {json.begin(), json.end()}});
  };
  protocol::StereoEstimate good;
  good.height_m = 2.5f;
  logjson::Json bad_type = logjson::to_json(good);
  bad_type["height_m"] = "high";
  logjson::Json missing = logjson::to_json(good);
  missing.erase("inliers");
  missing["extra"] = 1;
  message(0, 1000, logjson::dump(logjson::to_json(good)));
  message(1, 2000, logjson::dump(bad_type));
  message(2, 3000, logjson::dump(missing));
  message(3, 4000, "{\"stamp_ns\":");
  w.finish();
  const CheckReport r = check_log("schema.mcap", file);
  ASSERT_EQ(r.problems.size(), 4u);
  EXPECT_EQ(r.problems[0],
            "schema.mcap: /stereo_estimate sequence 1 (log time 2000 ns): field 'height_m' is "
            "string, the schema says [\"number\",\"null\"]");
  EXPECT_EQ(r.problems[1],
            "schema.mcap: /stereo_estimate sequence 2 (log time 3000 ns): field 'inliers' is "
            "missing");
  EXPECT_EQ(r.problems[2],
            "schema.mcap: /stereo_estimate sequence 2 (log time 3000 ns): field 'extra' is not in "
            "the schema");
  EXPECT_EQ(r.problems[3], "schema.mcap: /stereo_estimate sequence 3 (log time 4000 ns): not JSON");
}

}  // namespace
}  // namespace vireo::logread
