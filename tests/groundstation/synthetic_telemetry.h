/// @file
/// Telemetry like the demo's, made up from source time alone so that two consumers fed the same
/// calls get the same messages: a vehicle circling and climbing slowly (VehicleState, onboard and
/// truth), the vision estimates near it (AttitudeEstimate with a skyline, StereoEstimate), a
/// tracker that tracks (TrackingState), the agent's health and omni thumbnails. Header-only; used
/// by the panel tests and vireo-bench-groundstation.
#pragma once

#include <QBuffer>
#include <QByteArray>
#include <QColor>
#include <QImage>
#include <QPainter>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "link/thumbnail_frame.h"
#include "protocol/schema.h"

namespace vireo::gstest::synthetic {

inline std::int64_t stamp_ns(double t_s) {
  // A source clock that does not start at 0, as the simulator's does not.
  return 1'000'000'000'000 + static_cast<std::int64_t>(std::llround(t_s * 1e9));
}

inline protocol::StateEstimate estimate_at(double t_s, double offset) {
  protocol::StateEstimate e;
  e.valid = 1;
  e.roll_rad = static_cast<float>(0.1 * std::sin(0.7 * t_s) + offset);
  e.pitch_rad = static_cast<float>(0.05 * std::cos(0.5 * t_s) - offset);
  // A full turn every 30 s: the yaw lines cross +-180 deg.
  e.yaw_rad = static_cast<float>(std::remainder(0.2 * t_s + offset, 2 * M_PI));
  e.north_m = static_cast<float>(20 * std::sin(0.2 * t_s));
  e.east_m = static_cast<float>(20 * (1 - std::cos(0.2 * t_s)));
  e.down_m = static_cast<float>(-10 - 0.05 * t_s - offset);
  return e;
}

inline protocol::VehicleState vehicle_state(double t_s) {
  protocol::VehicleState s;
  s.stamp_ns = stamp_ns(t_s);
  s.onboard = estimate_at(t_s, 0.01);
  s.truth = estimate_at(t_s, 0);
  return s;
}

inline protocol::AttitudeEstimate attitude(double t_s) {
  protocol::AttitudeEstimate a;
  a.stamp_ns = stamp_ns(t_s);
  const protocol::StateEstimate e = estimate_at(t_s, 0.02);
  // Every 20th frame refused, as a real horizon now and then is.
  a.valid = std::llround(t_s * 15) % 20 != 0;
  if (!a.valid) a.reason = "too few skyline points";
  a.yaw_valid = a.valid;
  a.roll_rad = e.roll_rad;
  a.pitch_rad = e.pitch_rad;
  a.yaw_rad = static_cast<float>(0.2 * t_s);  // the compass: relative, unwrapped
  a.ellipse_cx_px = 320;
  a.ellipse_cy_px = 240;
  a.ellipse_a_px = 200;
  a.ellipse_b_px = 150;
  a.ellipse_angle_rad = e.roll_rad;
  for (int k = 0; k < 64; ++k) {
    const double th = 2 * M_PI * k / 64;
    a.skyline.push_back({static_cast<std::uint16_t>(320 + 200 * std::cos(th)),
                         static_cast<std::uint16_t>(240 + 150 * std::sin(th))});
  }
  return a;
}

inline protocol::StereoEstimate stereo(double t_s) {
  protocol::StereoEstimate s;
  s.stamp_ns = stamp_ns(t_s);
  s.valid = 1;
  s.motion_valid = 1;
  s.height_m = static_cast<float>(10.02 + 0.05 * t_s);
  // The odometry's own frame: x ahead, y right of its first frame, yaw since then.
  s.x_m = static_cast<float>(20 * std::sin(0.2 * t_s));
  s.y_m = static_cast<float>(20 * (1 - std::cos(0.2 * t_s)));
  s.yaw_rad = static_cast<float>(0.2 * t_s);
  s.matches = 400;
  s.inliers = 350;
  s.residual_m = 0.01f;
  return s;
}

inline protocol::TrackingState tracking(double t_s, std::uint64_t frame) {
  protocol::TrackingState s;
  s.stamp_ns = stamp_ns(t_s);
  s.frame_sequence = frame;
  s.state = 1;  // tracking
  s.u_px = static_cast<float>(320 + 30 * std::sin(t_s));
  s.v_px = static_cast<float>(240 + 20 * std::cos(t_s));
  s.box_x_px = s.u_px - 18;
  s.box_y_px = s.v_px - 18;
  s.box_width_px = s.box_height_px = 36;
  s.features = static_cast<std::uint16_t>(40 + frame % 7);
  s.match_score = static_cast<float>(0.9 + 0.05 * std::sin(3 * t_s));
  s.err_u_px = static_cast<float>(30 * std::sin(t_s));
  s.err_v_px = static_cast<float>(20 * std::cos(t_s));
  s.pan_move_cnt = static_cast<float>(2 * std::sin(t_s));
  s.tilt_move_cnt = static_cast<float>(std::cos(t_s));
  s.heading_change_rad = static_cast<float>(0.05 * std::sin(t_s));
  s.pan_cmd = static_cast<float>(128 + 40 * std::sin(0.3 * t_s));
  s.tilt_cmd = static_cast<float>(128 + 20 * std::cos(0.3 * t_s));
  return s;
}

inline protocol::AgentHealth health(double t_s) {
  protocol::AgentHealth h;
  h.uptime_ms = static_cast<std::uint64_t>(t_s * 1000);
  h.cpu_load_pct = static_cast<float>(80 + 5 * std::sin(t_s));
  h.rss_bytes = 300u << 20;
  h.health_rate_hz = 10;
  for (const char* loop : {"sim", "attitude", "stereo", "tracking", "telemetry"}) {
    protocol::LoopStat l;
    l.name = loop;
    l.rate_hz = static_cast<float>(15 + std::sin(t_s));
    l.period_max_ms = static_cast<float>(70 + 3 * std::cos(t_s));
    h.loops.push_back(l);
  }
  h.source = "sim:manual";
  h.cameras = {{"cam_omni", 640, 480, 15}, {"cam_left", 640, 480, 15}, {"cam_track", 640, 480, 30}};
  return h;
}

/// A 320 x 240 JPEG of a scene with some detail (sky, ground, a few boxes), encoded once.
inline std::shared_ptr<const std::vector<std::uint8_t>> thumbnail_jpeg() {
  QImage image(320, 240, QImage::Format_RGB32);
  QPainter p(&image);
  p.fillRect(0, 0, 320, 120, QColor(120, 170, 230));
  p.fillRect(0, 120, 320, 120, QColor(90, 120, 60));
  for (int k = 0; k < 12; ++k)
    p.fillRect(20 * k + 5, 100 + 7 * (k % 4), 12, 30, QColor(60, 50, 40));
  p.end();
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  image.save(&buffer, "JPEG", 70);
  return std::make_shared<const std::vector<std::uint8_t>>(bytes.begin(), bytes.end());
}

/// The omni thumbnail of source time `t_s`, decoded from `jpeg` as the link worker does.
inline gslink::ThumbnailFrame thumbnail(double t_s, std::uint64_t frame, std::int64_t arrived_ns,
                                        std::shared_ptr<const std::vector<std::uint8_t>> jpeg) {
  gslink::ThumbnailFrame f;
  f.info.camera = "cam_omni";
  f.info.frame_sequence = frame;
  f.info.stamp_ns = stamp_ns(t_s);
  f.info.full_width = 640;
  f.info.full_height = 480;
  f.info.width = 320;
  f.info.height = 240;
  f.info.encode_us = 3000;
  f.info.jpeg_bytes = static_cast<std::uint32_t>(jpeg->size());
  f.image = QImage::fromData(jpeg->data(), static_cast<int>(jpeg->size()), "JPEG");
  f.jpeg = std::move(jpeg);
  f.arrived_ns = arrived_ns;
  f.rtt_ms = 2;
  return f;
}

}  // namespace vireo::gstest::synthetic
