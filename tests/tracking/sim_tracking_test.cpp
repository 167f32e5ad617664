// The tracker on frames rendered by the simulator's tracking camera (cam_track), with truth from
// the simulator: a rendered frame shifted by known sub-pixel translations, and the van of the
// track-van scenario followed for 10 s while an oracle (pointing the platform at the van's true
// position, not at the tracker's output) keeps it in view. Truth in pixels: the van's centre
// projected with the camera pose the frame was rendered from.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "io/sources.h"
#include "sim/simulator.h"
#include "sim/source.h"
#include "tracking/scenes.h"
#include "tracking/tracker.h"

namespace vireo::tracking {
namespace {

constexpr double kVanHalfLength_m = 2.5, kVanHalfWidth_m = 1.0, kVanHeight_m = 2.0;

sim::Scenario track_van() {
  auto s = sim::load_scenario("track-van", VIREO_SCENARIO_DIR);
  EXPECT_TRUE(s.ok()) << s.error();
  sim::Scenario sc = s.ok() ? *s : sim::default_scenario();
  for (auto& cam : sc.cameras) cam.enabled = cam.name == "cam_track";  // render only that one
  return sc;
}

int track_index(const sim::Simulator& sim) {
  for (std::size_t i = 0; i < sim.cameras().size(); ++i) {
    if (sim.cameras()[i].name == "cam_track") return static_cast<int>(i);
  }
  return -1;
}

/// The van's centre and the bounding box of its 8 corners in the frame's pixels.
struct VanInImage {
  cv::Point2d centre_px;
  cv::Rect2d box_px;
  Eigen::Vector3d camera_p_m;  ///< van centre in the camera frame
};

std::optional<VanInImage> project_van(const sim::Simulator& sim, const sim::CameraFrame& f) {
  const auto targets = sim.targets_at(f.stamp_ns);
  const auto van = std::find_if(targets.begin(), targets.end(), [](const sim::TargetState& t) {
    return t.kind == sim::TargetKind::van;
  });
  if (van == targets.end()) return std::nullopt;
  const camera::PinholeCamera& cam = sim.cameras()[f.camera_index].pinhole;
  const geometry::Pose camera_T_world = f.world_T_camera.inverse();
  const geometry::Vec3 centre_w = van->world_p_m + geometry::Vec3(0, 0, -kVanHeight_m / 2);
  VanInImage v;
  v.camera_p_m = camera_T_world * centre_w;
  const auto c = cam.project(v.camera_p_m);
  if (!c) return std::nullopt;
  v.centre_px = {c->x(), c->y()};
  const double cy = std::cos(van->yaw_rad), sy = std::sin(van->yaw_rad);
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  for (int k = 0; k < 8; ++k) {
    const double a = (k & 1 ? 1 : -1) * kVanHalfLength_m, b = (k & 2 ? 1 : -1) * kVanHalfWidth_m;
    const geometry::Vec3 p_w = van->world_p_m + geometry::Vec3(a * cy - b * sy, a * sy + b * cy,
                                                               k & 4 ? -kVanHeight_m : 0.0);
    const auto p = cam.project(camera_T_world * p_w);
    if (!p) return std::nullopt;
    u0 = std::min(u0, p->x());
    v0 = std::min(v0, p->y());
    u1 = std::max(u1, p->x());
    v1 = std::max(v1, p->y());
  }
  v.box_px = {u0, v0, u1 - u0 + 1, v1 - v0 + 1};
  return v;
}

/// Points the platform at the van (a proportional step on the angles seen in the frame).
void point_at(sim::Simulator& sim, const VanInImage& v) {
  const auto& p = sim.scenario().pantilt;
  const double pan = sim.pantilt().pan_rad() + std::atan2(v.camera_p_m.x(), v.camera_p_m.z());
  const double tilt = sim.pantilt().tilt_rad() + std::atan2(v.camera_p_m.y(), v.camera_p_m.z());
  sim.command_pantilt(sim::servo_command_from_angle(p.pan, pan),
                      sim::servo_command_from_angle(p.tilt, tilt));
}

cv::Mat grey(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}

TEST(TrackerOnRenderedFrames, FollowsASubPixelShiftOfARenderedFrame) {
  sim::SimulatorOptions o;
  o.duration_s = 0.2;
  sim::Simulator sim(track_van(), o);
  std::optional<sim::CameraFrame> frame;
  while (auto e = sim.next()) {
    if (auto* f = std::get_if<sim::CameraFrame>(&*e)) {
      frame = *f;
      break;
    }
  }
  ASSERT_TRUE(frame.has_value());
  const auto van = project_van(sim, *frame);
  ASSERT_TRUE(van.has_value());
  const cv::Mat base = grey(frame->image);
  FrameRing ring;
  ring.push(base, 0, 0);
  Tracker tracker;
  const cv::Point2d c0(van->box_px.x + (van->box_px.width - 1) / 2,
                       van->box_px.y + (van->box_px.height - 1) / 2);
  const Selection s = tracker.select(ring, van->box_px, 0);
  ASSERT_TRUE(s.accepted) << s.reason;
  double worst = 0;
  for (int i = 1; i <= 30; ++i) {
    const cv::Point2d t(-0.77 * i, 0.29 * i + 0.25 * std::sin(i));
    ring.push(testing::shifted(base, t.x, t.y), i * 33'333'333LL, i);
    const TrackResult r = tracker.track(ring.newest());
    ASSERT_EQ(r.state, TrackState::tracking) << "frame " << i << ": " << r.reason;
    worst = std::max(worst, std::hypot(r.centre_px.x - c0.x - t.x, r.centre_px.y - c0.y - t.y));
  }
  EXPECT_LT(worst, 0.1);
  RecordProperty("worst_err_px", std::to_string(worst));
}

TEST(TrackerOnRenderedFrames, FollowsTheVanOfTrackVanForTenSecondsFromAHalfSecondOldBox) {
  sim::SimulatorOptions o;
  o.duration_s = 11.0;
  sim::Simulator sim(track_van(), o);
  const int cam = track_index(sim);
  ASSERT_GE(cam, 0);
  FrameRing ring;
  Tracker tracker;
  bool selected = false;
  std::deque<std::pair<std::uint64_t, cv::Rect2d>> boxes;  // the van's box in recent frames
  int frames = 0, tracking = 0, off_van = 0;
  double sum2 = 0, worst = 0;
  while (auto e = sim.next()) {
    auto* f = std::get_if<sim::CameraFrame>(&*e);
    if (f == nullptr || f->camera_index != cam) continue;
    const auto van = project_van(sim, *f);
    ASSERT_TRUE(van.has_value());
    point_at(sim, *van);
    ring.push(f->image, f->stamp_ns, f->sequence);
    boxes.emplace_back(f->sequence, van->box_px);
    if (boxes.size() > 16) boxes.pop_front();
    if (f->stamp_ns < 1'000'000'000) continue;  // let the oracle centre the van first
    // The operator's box, drawn on the frame 15 frames (500 ms) before the newest.
    auto inner = [](const cv::Rect2d& b) {
      return cv::Rect2d(b.x + 0.2 * b.width, b.y + 0.2 * b.height, 0.6 * b.width, 0.6 * b.height);
    };
    if (!selected) {
      const Selection s = tracker.select(ring, boxes.front().second, boxes.front().first);
      ASSERT_TRUE(s.accepted) << s.reason;
      EXPECT_EQ(s.frames_replayed, 15);
      ASSERT_EQ(s.result.state, TrackState::tracking) << s.result.reason;
      EXPECT_TRUE(inner(van->box_px).contains(s.result.centre_px));
      selected = true;
      continue;
    }
    const TrackResult r = tracker.track(ring.newest());
    ++frames;
    if (r.state != TrackState::tracking) continue;
    ++tracking;
    // On the van: inside the central 60% of its projected bounding box. The features sit on the
    // van's visible faces (mostly the roof), so the centre is not the projection of the van's
    // 3D centre; the distance to it is reported, bounded loosely.
    if (!inner(van->box_px).contains(r.centre_px)) ++off_van;
    const cv::Point2d d = r.centre_px - van->centre_px;
    const double err = std::hypot(d.x, d.y);
    sum2 += err * err;
    worst = std::max(worst, err);
  }
  ASSERT_GE(frames, 280);
  EXPECT_GE(tracking, frames - 3) << "frames not tracking";
  const double rms = std::sqrt(sum2 / std::max(1, tracking));
  EXPECT_EQ(off_van, 0) << "frames with the centre off the van";
  EXPECT_LT(rms, 15.0);
  EXPECT_LT(worst, 25.0);
  RecordProperty("rms_err_px", std::to_string(rms));
  RecordProperty("max_err_px", std::to_string(worst));
  std::printf("van: %d frames, %d tracking, error RMS %.2f px, max %.2f px\n", frames, tracking,
              rms, worst);
}

}  // namespace
}  // namespace vireo::tracking
