#include "runtime/attitude_loop.h"

#include <cmath>

namespace vireo::runtime {
namespace {

constexpr const char* kHeader =
    "timestamp_ns,roll_rad,pitch_rad,yaw_rad,valid,roll_pitch_valid,yaw_valid,points_used,"
    "residual_rad,compass_score,reason";

}  // namespace

base::Result<std::unique_ptr<AttitudeLoop>, std::string> AttitudeLoop::create(
    const sensor::CameraInfo& camera, VisionLoopConfig config, Publish publish) {
  if (camera.model != sensor::CameraInfo::Model::omni) {
    return "attitude: " + camera.name + " is not an omni camera";
  }
  std::unique_ptr<CsvFile> csv;
  if (config.estimates_dir) {
    auto f = CsvFile::create(*config.estimates_dir, "attitude.csv", kHeader);
    if (!f) return "--estimates: " + f.error();
    csv = std::move(*f);
  }
  std::unique_ptr<AttitudeLoop> loop(new AttitudeLoop(camera, config, std::move(publish)));
  loop->csv_ = std::move(csv);
  return loop;
}

AttitudeLoop::AttitudeLoop(const sensor::CameraInfo& camera, VisionLoopConfig config,
                           Publish publish)
    : camera_(camera.name),
      skyline_(camera.omni(), camera.body_T_sensor, camera.mask),
      compass_(camera.omni(), camera.body_T_sensor, camera.mask),
      publish_(std::move(publish)),
      worker_(std::make_unique<LoopWorker>("attitude", camera.rate_hz > 0 ? 1 / camera.rate_hz : 1,
                                           config.lockstep)) {}

AttitudeLoop::~AttitudeLoop() {
  worker_.reset();
}

void AttitudeLoop::on_frame(const sensor::Frame& frame) {
  if (frame.image.empty() || frame.image.type() != CV_8UC3) return;
  worker_->submit([this, frame] { process(frame); });
}

void AttitudeLoop::process(const sensor::Frame& frame) {
  const attitude::SkylineEstimate s = skyline_.estimate(frame.image);
  std::optional<geometry::EulerZyx> level;
  if (s.valid) level = geometry::EulerZyx{s.roll_rad, s.pitch_rad, 0};
  const attitude::CompassEstimate c = compass_.update(frame.image, level);
  const bool valid = s.valid && c.valid;
  const std::string reason = !s.valid ? s.reason : c.reason;
  if (csv_) {
    const double nan = std::nan("");
    std::string line = std::to_string(frame.stamp_ns);
    auto add = [&line](const std::string& field) {
      line += ',';
      line += field;
    };
    add(csv_number(s.valid ? s.roll_rad : nan));
    add(csv_number(s.valid ? s.pitch_rad : nan));
    add(csv_number(c.valid ? c.yaw_rad : nan));
    add(valid ? "1" : "0");
    add(s.valid ? "1" : "0");
    add(c.valid ? "1" : "0");
    add(std::to_string(s.points_used));
    add(csv_number(s.residual_rad));
    add(csv_number(c.score));
    add(csv_text(reason));
    csv_->write(line);
  }
  if (!publish_) return;
  protocol::AttitudeEstimate m;
  m.stamp_ns = frame.stamp_ns;
  m.valid = s.valid;
  m.reason = reason.substr(0, 64);
  m.roll_rad = static_cast<float>(s.roll_rad);
  m.pitch_rad = static_cast<float>(s.pitch_rad);
  m.yaw_rad = static_cast<float>(c.yaw_rad);
  m.yaw_valid = c.valid;
  m.points_used = static_cast<std::uint16_t>(std::max(0, s.points_used));
  m.residual_rad = static_cast<float>(s.residual_rad);
  m.compass_score = static_cast<float>(c.score);
  if (s.has_ellipse) {
    m.ellipse_cx_px = static_cast<float>(s.ellipse_cx_px);
    m.ellipse_cy_px = static_cast<float>(s.ellipse_cy_px);
    m.ellipse_a_px = static_cast<float>(s.ellipse_a_px / 2);
    m.ellipse_b_px = static_cast<float>(s.ellipse_b_px / 2);
    m.ellipse_angle_rad = static_cast<float>(s.ellipse_angle_deg * M_PI / 180);
  }
  for (const auto& p : s.skyline_px) {
    if (m.skyline.size() == 64) break;
    if (p.x() < 0 || p.y() < 0 || p.x() > 65535 || p.y() > 65535) continue;
    m.skyline.push_back({static_cast<std::uint16_t>(std::lround(p.x())),
                         static_cast<std::uint16_t>(std::lround(p.y()))});
  }
  publish_(m);
}

}  // namespace vireo::runtime
