// A flight log written with the real recorder, and what was written into it, for the logread
// and vireo-log tests.
#pragma once

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "recorder/recorder.h"

namespace vireo::logread::logtest {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path = fs::temp_directory_path() /
                  ("vireo-logread-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
  static inline int counter = 0;
};

inline std::vector<std::uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
inline void write_bytes(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

constexpr std::int64_t kStartNs = 1'766'361'600'000'000'000;  // 2025-12-22T00:00:00Z

/// What the fixture recorded.
struct Written {
  std::vector<protocol::VehicleState> vehicle;    // 50 Hz
  std::vector<protocol::TrackingState> tracking;  // 30 Hz
  std::vector<protocol::AgentHealth> health;      // 1 Hz, loops of varying length
  std::vector<std::pair<std::int64_t, recorder::LogEvent>> events;
  std::vector<std::pair<std::int64_t, recorder::CompressedImage>> images;  // "/thumbnail"
  std::vector<std::uint8_t> controller;  // attached as controllers/pan.v3.json
};

inline std::int64_t vehicle_time(int i) {
  return kStartNs + i * 20'000'000LL;
}
inline std::int64_t tracking_time(int i) {
  return kStartNs + 5'000'000 + i * 33'333'333LL;
}

/// Ten seconds of a flight into `file`.
inline Written write_log(const fs::path& file) {
  Written w;
  auto opened = recorder::Recorder::open(file, {},
                                         {{"agent_version", "0.9.0-test"},
                                          {"source", "sim:manual"},
                                          {"seed", "7"},
                                          {"sensor.cam_track.yaml", "width: 640\nheight: 480\n"}});
  if (!opened) return w;
  auto& rec = **opened;
  for (int i = 0; i < 500; ++i) {
    protocol::VehicleState v;
    v.stamp_ns = vehicle_time(i);
    v.onboard.valid = 1;
    v.onboard.roll_rad = 0.001f * static_cast<float>(i) - 0.2f;
    v.onboard.pitch_rad = 1.0f / 3.0f;
    v.onboard.yaw_rad = i == 7 ? std::numeric_limits<float>::quiet_NaN() : -3.14159274f;
    v.onboard.north_m = 1e-7f * static_cast<float>(i);
    v.onboard.vn_mps = 12345.678f;
    v.truth.down_m = -std::numeric_limits<float>::max();
    v.pan_rad = std::numeric_limits<float>::denorm_min();
    v.pan_cmd = 127.5f;
    rec.record("/vehicle_state", v.stamp_ns, v);
    w.vehicle.push_back(v);
  }
  for (int i = 0; i < 300; ++i) {
    protocol::TrackingState t;
    t.stamp_ns = tracking_time(i);
    t.frame_sequence = static_cast<std::uint64_t>(i);
    t.state = 1;
    t.u_px = 300.25f + 0.1f * static_cast<float>(i);
    t.v_px = 200.5f;
    t.reason = i % 7 == 0 ? "coasting, \"3\" features\nleft" : "";
    t.pan_rules.assign(static_cast<std::size_t>(i % 4), static_cast<std::uint8_t>(i));
    rec.record("/tracking_state", t.stamp_ns, t);
    w.tracking.push_back(t);
  }
  for (int i = 0; i < 10; ++i) {
    protocol::AgentHealth h;
    h.uptime_ms = 1000u * static_cast<unsigned>(i);
    h.cpu_load_pct = 42.5f;
    h.rss_bytes = 123456789;
    h.source = "sim:manual";
    for (int k = 0; k <= i % 3; ++k) {
      protocol::LoopStat s;
      s.name = "loop" + std::to_string(k);
      s.rate_hz = 30.0f + static_cast<float>(k);
      h.loops.push_back(s);
    }
    rec.record("/agent_health", kStartNs + i * 1'000'000'000LL + 1, h);
    w.health.push_back(h);
  }
  const std::int64_t t_installed = kStartNs + 2'000'000'000;
  recorder::LogEvent start, selected, installed, stop;
  start.kind = "start";
  start.text = "sim:manual, seed 7";
  selected.kind = "template_selected";
  selected.camera = "cam_track";
  selected.frame_stamp_ns = kStartNs + 1'400'000'000;
  selected.x_px = 100.5;
  selected.y_px = 80;
  selected.width_px = 40;
  selected.height_px = 30;
  installed.kind = "controller_installed";
  installed.slot = "pan";
  installed.version = 3;
  installed.sha256 = "ab12";
  installed.attachment = "controllers/pan.v3.json";
  stop.kind = "stop";
  stop.text = "operator";
  w.events = {{kStartNs + 1, start},
              {kStartNs + 1'500'000'000, selected},
              {t_installed, installed},
              {kStartNs + 9'000'000'000, stop}};
  for (auto& [t, e] : w.events) rec.record_event(t, e);
  for (int i = 0; i < 20; ++i) {
    recorder::CompressedImage image;
    image.frame_id = "cam_track";
    for (int k = 0; k < 300 + i; ++k) image.data.push_back(static_cast<std::uint8_t>(k * 7 + i));
    const std::int64_t t = kStartNs + 3'000'000 + i * 100'000'000LL;
    rec.record_image("/thumbnail", t, image);
    w.images.emplace_back(t, image);
  }
  const std::string controller = R"({"name":"pan","version":3})";
  w.controller.assign(controller.begin(), controller.end());
  rec.attach("controllers/pan.v3.json", "application/json", t_installed, w.controller);
  rec.close();
  return w;
}

}  // namespace vireo::logread::logtest
