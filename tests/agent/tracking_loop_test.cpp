// The tracking loop in-process, lock-step: what it does with an operator's selection whose frame
// it never processed (a frame the worker dropped under load).
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "runtime/controller_files.h"
#include "runtime/tracking_loop.h"

namespace vireo::runtime {
namespace {

constexpr std::int64_t kPeriodNs = 33'333'333;  // 30 Hz

io::CameraInfo track_camera() {
  io::CameraInfo c;
  c.name = "cam_track";
  c.width = 640;
  c.height = 480;
  c.rate_hz = 30;
  c.intrinsics = {686, 686, 320, 240};
  return c;
}

// Textured ground with a checkered mark at the centre; the same every frame.
cv::Mat scene() {
  cv::Mat grey(480, 640, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(grey, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(grey, grey, cv::Size(0, 0), 1.5);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      cv::rectangle(grey, cv::Rect(308 + 6 * i, 228 + 6 * j, 6, 6),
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
};

LoopUnderTest start() {
  LoopUnderTest r;
  auto c = load_controllers(VIREO_CONTROLLERS_DIR);
  EXPECT_TRUE(c.ok()) << c.error();
  r.controllers = std::move(c.value());
  TrackingLoopConfig cfg;
  cfg.lockstep = true;
  auto loop = TrackingLoop::create(
      track_camera(), *r.controllers, nullptr, cfg, [](const protocol::TrackingState&) {},
      [log = r.log](const std::string& m) { log->push_back(m); });
  EXPECT_TRUE(loop.ok()) << loop.error();
  r.loop = std::move(loop.value());
  return r;
}

// Frames 0..9, all but `missing` (the one the worker dropped).
void feed(TrackingLoop& loop, std::uint64_t missing) {
  const cv::Mat image = scene();
  for (std::uint64_t k = 0; k < 10; ++k) {
    if (k == missing) continue;
    io::Frame f;
    f.camera = "cam_track";
    f.stamp_ns = static_cast<std::int64_t>(k) * kPeriodNs;
    f.sequence = k;
    f.image = image;
    loop.on_frame(f);
  }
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

}  // namespace
}  // namespace vireo::runtime
