// The tracking loop in-process, lock-step: what it does with an operator's selection whose frame
// it never processed (a frame the worker dropped under load); the servoing's geometry from the
// camera's calibration, and a camera without a pan-tilt mount tracked without servoing.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "io/sources.h"
#include "runtime/controller_files.h"
#include "runtime/servo_geometry.h"
#include "runtime/tracking_loop.h"
#include "sim/scenario.h"
#include "sim/source.h"

namespace vireo::runtime {
namespace {

constexpr std::int64_t kPeriodNs = 33'333'333;  // 30 Hz

sensor::CameraInfo track_camera() {
  sensor::CameraInfo c;
  c.name = "cam_track";
  c.width = 640;
  c.height = 480;
  c.rate_hz = 30;
  c.intrinsics = {686, 686, 320, 240};
  return c;
}

// Textured ground with a checkered mark at the centre; the same every frame.
cv::Mat scene(cv::Size size = {640, 480}) {
  cv::Mat grey(size, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(grey, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(grey, grey, cv::Size(0, 0), 1.5);
  const int u0 = size.width / 2 - 12, v0 = size.height / 2 - 12;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      cv::rectangle(grey, cv::Rect(u0 + 6 * i, v0 + 6 * j, 6, 6),
                    cv::Scalar((i + j) % 2 ? 250 : 10), cv::FILLED);
    }
  }
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

struct LoopUnderTest {
  std::unique_ptr<control::ControllerSet> controllers;
  std::unique_ptr<TrackingLoop> loop;
  std::shared_ptr<std::vector<std::string>> log = std::make_shared<std::vector<std::string>>();
  std::shared_ptr<std::vector<protocol::TrackingState>> states =
      std::make_shared<std::vector<protocol::TrackingState>>();
};

// What the loop commands, recorded.
class RecordingActuators : public sensor::Actuators {
 public:
  void command_pantilt(double pan_cmd, double tilt_cmd) override {
    std::lock_guard lock(mutex_);
    pantilt.emplace_back(pan_cmd, tilt_cmd);
  }
  void command_heading(double) override {
    std::lock_guard lock(mutex_);
    ++heading;
  }
  void release_heading() override {}
  std::vector<std::pair<double, double>> pantilt;
  int heading = 0;

 private:
  std::mutex mutex_;
};

LoopUnderTest start(const sensor::CameraInfo& camera = track_camera(),
                    sensor::Actuators* actuators = nullptr, bool heading_control = false) {
  LoopUnderTest r;
  auto c = load_controllers(VIREO_CONTROLLERS_DIR);
  EXPECT_TRUE(c.ok()) << c.error();
  r.controllers = std::move(c.value());
  TrackingLoopConfig cfg;
  cfg.lockstep = true;
  cfg.heading_control = heading_control;
  auto loop = TrackingLoop::create(
      camera, *r.controllers, actuators, cfg,
      [states = r.states](const protocol::TrackingState& m) { states->push_back(m); },
      [log = r.log](const std::string& m) { log->push_back(m); });
  EXPECT_TRUE(loop.ok()) << loop.error();
  r.loop = std::move(loop.value());
  return r;
}

// Frames first..first+count-1, all but `missing` (the one the worker dropped); the scene shifted
// by `shift_px` (the mark then sits right of and below the centre).
void feed(TrackingLoop& loop, std::uint64_t missing, std::uint64_t first = 0,
          std::uint64_t count = 10, int shift_px = 0, cv::Size size = {640, 480}) {
  cv::Mat image = scene(size);
  if (shift_px != 0) {
    const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, shift_px, 0, 1, shift_px);
    cv::warpAffine(image, image, M, image.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  }
  for (std::uint64_t k = first; k < first + count; ++k) {
    if (k == missing) continue;
    sensor::Frame f;
    f.camera = "cam_track";
    f.stamp_ns = static_cast<std::int64_t>(k) * kPeriodNs;
    f.sequence = k;
    f.image = image;
    loop.on_frame(f);
  }
}

// A platform that is not the simulator's: 800x600, fu 500, fv 520, pan -60..+120°, tilt
// -45..+45°.
sensor::CameraInfo other_platform_camera() {
  sensor::CameraInfo c = track_camera();
  c.width = 800;
  c.height = 600;
  c.intrinsics = {500, 520, 400, 300};
  sensor::PanTiltMount m;
  m.pan_min_rad = -M_PI / 3;
  m.pan_max_rad = 2 * M_PI / 3;
  m.tilt_min_rad = -M_PI / 4;
  m.tilt_max_rad = M_PI / 4;
  c.pantilt = m;
  return c;
}

protocol::SelectTemplate box_on_frame(std::uint64_t k) {
  return {"cam_track", k, static_cast<std::int64_t>(k) * kPeriodNs, 302, 222, 36, 36};
}

TEST(TrackingLoop, ASelectionOnADroppedFrameTakesTheNearestFrameTheLoopKept) {
  LoopUnderTest r = start();
  feed(*r.loop, 5);
  EXPECT_EQ(r.loop->select(box_on_frame(5)), "");
  ASSERT_FALSE(r.log->empty());
  // Frames 4 and 6 are equally near; either stands in, and the log says which.
  const std::string& m = r.log->back();
  EXPECT_TRUE(
      m.rfind("template selected on cam_track frame 4 (frame 5 was dropped by the loop)", 0) == 0 ||
      m.rfind("template selected on cam_track frame 6 (frame 5 was dropped by the loop)", 0) == 0)
      << m;
}

TEST(TrackingLoop, ASelectionOnAFrameKeptNamesThatFrame) {
  LoopUnderTest r = start();
  feed(*r.loop, 99);
  EXPECT_EQ(r.loop->select(box_on_frame(5)), "");
  ASSERT_FALSE(r.log->empty());
  EXPECT_EQ(r.log->back(), "template selected on cam_track frame 5: 36x36 px");
}

TEST(TrackingLoop, ASelectionMoreThanTwoFramesFromAnyKeptFrameIsRejected) {
  LoopUnderTest r = start();
  feed(*r.loop, 99);
  // Three frame periods after the newest frame (9, at 0.300 s).
  EXPECT_EQ(r.loop->select(box_on_frame(12)),
            "select_template: no frame at t = 0.400 s in the ring (it holds 0.000 .. 0.300 s)");
  EXPECT_EQ(r.loop->select(box_on_frame(11)), "");  // two periods: the newest stands in
}

// Every geometric field of the servoing comes from the camera: a platform unlike the
// simulator's gets its own scale, not the simulated camera's 8.45 px per count.
TEST(ServoGeometry, EveryFieldComesFromTheCamerasCalibration) {
  const auto c = servo_config(other_platform_camera());
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_DOUBLE_EQ(c->image_width_px, 800);
  EXPECT_DOUBLE_EQ(c->image_height_px, 600);
  EXPECT_DOUBLE_EQ(c->pan_min_cmd, 0);
  EXPECT_DOUBLE_EQ(c->pan_max_cmd, 255);
  EXPECT_DOUBLE_EQ(c->tilt_min_cmd, 0);
  EXPECT_DOUBLE_EQ(c->tilt_max_cmd, 255);
  EXPECT_NEAR(c->pan_rad_per_cnt, M_PI / 255, 1e-15);  // 180° over the scale
  EXPECT_NEAR(c->tilt_rad_per_cnt, M_PI / 2 / 255, 1e-15);
  EXPECT_NEAR(c->tilt_min_rad, -M_PI / 4, 1e-15);
  EXPECT_NEAR(c->pan_px_per_cnt, 500 * M_PI / 255, 1e-12);  // 6.16 px per count
  EXPECT_NEAR(c->tilt_px_per_cnt, 520 * M_PI / 2 / 255, 1e-12);
  EXPECT_NEAR(c->pan_ahead_cmd, 85, 1e-9);  // pan 0 is a third of the way from -60 to +120°
  EXPECT_FALSE(c->heading_enabled);
}

// The simulator's cam_track, as its source describes it, gives the reference platform that
// ServoConfig's defaults (for tests) stand for.
TEST(ServoGeometry, TheSimulatorsCameraGivesTheReferencePlatform) {
  const sim::Scenario sc = sim::default_scenario();
  const sensor::CameraInfo* track = nullptr;
  std::vector<sensor::CameraInfo> cams;
  for (const sim::CameraSpec& spec : sc.cameras)
    cams.push_back(sim::camera_info(spec, sc.pantilt, {}));
  for (const sensor::CameraInfo& cam : cams) {
    if (cam.name == "cam_track") track = &cam;
  }
  ASSERT_NE(track, nullptr);
  const auto c = servo_config(*track);
  ASSERT_TRUE(c.ok()) << c.error();
  const control::ServoConfig d;
  EXPECT_DOUBLE_EQ(c->image_width_px, d.image_width_px);
  EXPECT_DOUBLE_EQ(c->image_height_px, d.image_height_px);
  EXPECT_NEAR(c->pan_rad_per_cnt, d.pan_rad_per_cnt, 1e-12);
  EXPECT_NEAR(c->tilt_rad_per_cnt, d.tilt_rad_per_cnt, 1e-12);
  EXPECT_NEAR(c->tilt_min_rad, d.tilt_min_rad, 1e-12);
  EXPECT_NEAR(c->pan_px_per_cnt, d.pan_px_per_cnt, 0.01);  // 8.45
  EXPECT_NEAR(c->tilt_px_per_cnt, d.tilt_px_per_cnt, 0.01);
  EXPECT_NEAR(c->pan_ahead_cmd, d.pan_ahead_cmd, 1e-9);
}

TEST(ServoGeometry, ACameraThatCannotBeServoedSaysWhy) {
  const auto none = servo_config(track_camera());
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error(),
            "cam_track: no pantilt: block in its sensor.yaml (pan_range_rad, tilt_range_rad; "
            "docs/datasets.md), so no platform to servo");
  sensor::CameraInfo omni = other_platform_camera();
  omni.model = sensor::CameraInfo::Model::omni;
  omni.intrinsics = {0.99, 150, -150, 320, 240};
  ASSERT_FALSE(servo_config(omni).ok());
  EXPECT_EQ(servo_config(omni).error(),
            "cam_track: servoing needs a pinhole camera's focal lengths (fu, fv)");
  sensor::CameraInfo flat = other_platform_camera();
  flat.pantilt->tilt_max_rad = flat.pantilt->tilt_min_rad;
  ASSERT_FALSE(servo_config(flat).ok());
  EXPECT_EQ(servo_config(flat).error(),
            "cam_track: pantilt: tilt_range_rad must be [min, max] with min < max");
}

// With a mount, the loop servoes: the mark right of and below the centre moves the platform
// right and down, from where the platform was.
TEST(TrackingLoop, ACameraWithAPanTiltMountIsServoed) {
  RecordingActuators act;
  LoopUnderTest r = start(other_platform_camera(), &act, /*heading_control=*/true);
  EXPECT_TRUE(r.loop->servoing());
  const cv::Size size(800, 600);
  feed(*r.loop, 99, 0, 10, 0, size);
  protocol::SelectTemplate box = box_on_frame(9);
  box.x_px += 80;  // the mark sits at (400, 300), the centre of the 800x600 image
  box.y_px += 60;
  EXPECT_EQ(r.loop->select(box), "");
  feed(*r.loop, 99, 10, 5, 6, size);  // the mark 6 px right and down
  ASSERT_FALSE(act.pantilt.empty());
  EXPECT_GT(act.pantilt.back().first, 127.5);
  EXPECT_GT(act.pantilt.back().second, 127.5);
  EXPECT_GT(act.heading, 0);  // the operator's switch is on
  for (const std::string& m : *r.log) EXPECT_EQ(m.find("without servoing"), std::string::npos) << m;
}

// Without a mount the loop tracks, commands nothing, not even the heading with the switch on,
// and says why once.
TEST(TrackingLoop, ACameraWithoutAPanTiltMountIsTrackedWithoutServoing) {
  RecordingActuators act;
  LoopUnderTest r = start(track_camera(), &act, /*heading_control=*/true);
  EXPECT_FALSE(r.loop->servoing());
  EXPECT_EQ(r.loop->no_servo_reason(), servo_config(track_camera()).error());
  feed(*r.loop, 99);
  EXPECT_EQ(r.loop->select(box_on_frame(9)), "");
  feed(*r.loop, 99, 10, 10, 6);  // the mark 6 px right and down: tracked, not followed
  ASSERT_FALSE(r.states->empty());
  EXPECT_EQ(r.states->back().state, 1);  // tracking
  EXPECT_NEAR(r.states->back().u_px, 326, 1);
  EXPECT_EQ(r.states->back().pan_move_cnt, 0);
  EXPECT_EQ(r.loop->release(), "");
  protocol::SelectTemplate again = box_on_frame(19);
  again.x_px += 6;
  again.y_px += 6;
  EXPECT_EQ(r.loop->select(again), "");
  feed(*r.loop, 99, 20, 10, 6);
  EXPECT_EQ(r.states->back().state, 1);
  EXPECT_TRUE(act.pantilt.empty());
  EXPECT_EQ(act.heading, 0);
  int said = 0;
  for (const std::string& m : *r.log) {
    if (m.find("without servoing") != std::string::npos) {
      ++said;
      EXPECT_EQ(m,
                "tracking cam_track without servoing (no platform or heading commands): "
                "cam_track: no pantilt: block in its sensor.yaml (pan_range_rad, "
                "tilt_range_rad; docs/datasets.md), so no platform to servo");
    }
  }
  EXPECT_EQ(said, 1);
}

}  // namespace
}  // namespace vireo::runtime
