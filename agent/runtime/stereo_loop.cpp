#include "runtime/stereo_loop.h"

#include <cmath>

namespace vireo::runtime {
namespace {

constexpr const char* kHeader =
    "timestamp_ns,height_m,x_m,y_m,yaw_rad,valid,motion_valid,matches,inliers,residual_m,reason";

}  // namespace

base::Result<std::unique_ptr<StereoLoop>, std::string> StereoLoop::create(
    const sensor::CameraInfo& left, const sensor::CameraInfo& right, VisionLoopConfig config,
    Publish publish) {
  auto rig = stereo::make_rig(left, right);
  if (!rig) return "stereo: " + rig.error();
  std::unique_ptr<CsvFile> csv;
  if (config.estimates_dir) {
    auto f = CsvFile::create(*config.estimates_dir, "stereo.csv", kHeader);
    if (!f) return "--estimates: " + f.error();
    csv = std::move(*f);
  }
  std::unique_ptr<StereoLoop> loop(
      new StereoLoop(std::move(*rig), left.name, right.name, config, std::move(publish)));
  loop->csv_ = std::move(csv);
  return loop;
}

StereoLoop::StereoLoop(stereo::StereoRig rig, std::string left, std::string right,
                       VisionLoopConfig config, Publish publish)
    : left_name_(std::move(left)),
      right_name_(std::move(right)),
      odometry_(std::move(rig)),
      publish_(std::move(publish)),
      worker_(std::make_unique<LoopWorker>("stereo", 1.0 / 15, config.lockstep)) {}

StereoLoop::~StereoLoop() {
  worker_.reset();
}

void StereoLoop::on_frame(const sensor::Frame& frame) {
  if (frame.image.empty()) return;
  if (frame.camera == left_name_) {
    pending_left_ = frame;
  } else if (frame.camera == right_name_) {
    pending_right_ = frame;
  } else {
    return;
  }
  // A pair is two frames with the same stamp; an unpaired one is replaced by the next.
  if (pending_left_ && pending_right_ && pending_left_->stamp_ns == pending_right_->stamp_ns) {
    worker_->submit(
        [this, l = std::move(*pending_left_), r = std::move(*pending_right_)] { process(l, r); });
    pending_left_.reset();
    pending_right_.reset();
  }
}

void StereoLoop::process(const sensor::Frame& left, const sensor::Frame& right) {
  const stereo::OdometryEstimate e = odometry_.update(left.image, right.image, left.stamp_ns);
  const bool height_valid = e.height.valid;
  const std::string reason = e.reason;
  if (csv_) {
    const double nan = std::nan("");
    std::string line = std::to_string(left.stamp_ns);
    auto add = [&line](const std::string& field) {
      line += ',';
      line += field;
    };
    add(csv_number(height_valid ? e.body_height_m : nan));
    add(csv_number(e.valid ? e.x_m : nan));
    add(csv_number(e.valid ? e.y_m : nan));
    add(csv_number(e.valid ? e.yaw_rad : nan));
    add(e.valid ? "1" : "0");
    add(e.motion_valid ? "1" : "0");
    add(std::to_string(e.height.matched));
    add(std::to_string(e.height.inliers));
    add(csv_number(e.height.residual_m));
    add(csv_text(reason));
    csv_->write(line);
  }
  if (!publish_) return;
  protocol::StereoEstimate m;
  m.stamp_ns = left.stamp_ns;
  m.valid = height_valid;
  m.reason = reason.substr(0, 64);
  m.height_m = static_cast<float>(e.body_height_m);
  m.x_m = static_cast<float>(e.x_m);
  m.y_m = static_cast<float>(e.y_m);
  m.yaw_rad = static_cast<float>(e.yaw_rad);
  m.motion_valid = e.motion_valid;
  m.matches = static_cast<std::uint16_t>(std::max(0, e.height.matched));
  m.inliers = static_cast<std::uint16_t>(std::max(0, e.height.inliers));
  m.residual_m = static_cast<float>(e.height.residual_m);
  publish_(m);
}

}  // namespace vireo::runtime
