// The tracker on synthetic sequences with exact truth: sub-pixel translation, a moving target on
// a static background, a growing target, latency compensation through the ring, loss under
// occlusion and re-acquisition, and the selections it must reject.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include "tracking/scenes.h"
#include "tracking/tracker.h"

namespace vireo::tracking {
namespace {

using testing::box_at;
using testing::compose;
using testing::shifted;
using testing::texture;

constexpr std::int64_t kFrameNs = 33'333'333;  // 30 Hz
const cv::Size kImage(640, 480);

double dist(cv::Point2d a, cv::Point2d b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

/// A moving target (its own texture) on a static background, with sensor noise.
struct TargetScene {
  cv::Mat background = texture(kImage, 1);
  cv::Mat target = texture(cv::Size(60, 60), 2);
  double noise = 2.0;

  cv::Mat frame(cv::Point2d centre, int i, double scale = 1.0) const {
    cv::Mat f = compose(background, target, centre, scale);
    testing::add_noise(f, noise, 1000 + i);
    return f;
  }
};

/// Linear motion of the target centre.
cv::Point2d linear(int i) {
  return {200 + 2.7 * i, 220 + 1.3 * i};
}

TEST(Tracker, FollowsAPureSubPixelTranslationToATenthOfAPixel) {
  const cv::Mat base = texture(kImage, 7);
  FrameRing ring;
  Tracker tracker;
  const cv::Point2d c0(320.3, 240.6);
  ring.push(base, 0, 0);
  const Selection s = tracker.select(ring, box_at(c0, 64, 64), 0);
  ASSERT_TRUE(s.accepted) << s.reason;
  EXPECT_GE(s.features, 50);
  double worst = 0;
  for (int i = 1; i <= 60; ++i) {
    // Irregular sub-pixel steps, up to ~40 px in all.
    const cv::Point2d t(0.63 * i + 0.2 * std::sin(i), -0.41 * i + 0.3 * std::cos(0.7 * i));
    ring.push(shifted(base, t.x, t.y), i * kFrameNs, i);
    const TrackResult r = tracker.track(ring.newest());
    ASSERT_EQ(r.state, TrackState::tracking) << "frame " << i << ": " << r.reason;
    worst = std::max(worst, dist(r.centre_px, c0 + t));
    EXPECT_NEAR(r.box_px.width, 64, 0.5);
  }
  EXPECT_LT(worst, 0.1);
  RecordProperty("worst_err_px", std::to_string(worst));
}

TEST(Tracker, FollowsAMovingTargetOverAStaticBackground) {
  const TargetScene scene;
  FrameRing ring;
  Tracker tracker;
  ring.push(scene.frame(linear(0), 0), 0, 0);
  const Selection s = tracker.select(ring, box_at(linear(0), 60, 60), 0);
  ASSERT_TRUE(s.accepted) << s.reason;
  double worst = 0;
  for (int i = 1; i <= 90; ++i) {
    ring.push(scene.frame(linear(i), i), i * kFrameNs, i);
    const TrackResult r = tracker.track(ring.newest());
    ASSERT_EQ(r.state, TrackState::tracking) << "frame " << i << ": " << r.reason;
    worst = std::max(worst, dist(r.centre_px, linear(i)));
    EXPECT_GT(r.match_score, 0.8);
    EXPECT_GE(r.features, 20);
  }
  EXPECT_LT(worst, 0.3);
  RecordProperty("worst_err_px", std::to_string(worst));
}

TEST(Tracker, FollowsAGrowingTargetAndItsScale) {
  const TargetScene scene;
  FrameRing ring;
  Tracker tracker;
  const cv::Point2d c(300.2, 250.7);
  ring.push(scene.frame(c, 0), 0, 0);
  ASSERT_TRUE(tracker.select(ring, box_at(c, 60, 60), 0).accepted);
  TrackResult r;
  for (int i = 1; i <= 40; ++i) {  // +1% a frame: 1.49x in all
    const double scale = std::pow(1.01, i);
    ring.push(scene.frame(c + cv::Point2d(i, -0.5 * i), i, scale), i * kFrameNs, i);
    r = tracker.track(ring.newest());
    ASSERT_EQ(r.state, TrackState::tracking) << "frame " << i << ": " << r.reason;
    EXPECT_LT(dist(r.centre_px, c + cv::Point2d(i, -0.5 * i)), 0.5) << "frame " << i;
  }
  EXPECT_NEAR(r.box_px.width / 60, std::pow(1.01, 40), 0.03);
}

TEST(Tracker, BoxFromAFrameHalfASecondOldEndsOnTheTargetInTheNewest) {
  const TargetScene scene;
  FrameRing ring;
  for (int i = 0; i <= 30; ++i) ring.push(scene.frame(linear(i), i), i * kFrameNs, i);
  // The operator drew the box on frame 15, 15 frames (500 ms) before the newest.
  Tracker tracker;
  const Selection s = tracker.select(ring, box_at(linear(15), 60, 60), 15);
  ASSERT_TRUE(s.accepted) << s.reason;
  EXPECT_EQ(s.frames_replayed, 15);
  EXPECT_EQ(s.result.frame_id, 30u);
  ASSERT_EQ(s.result.state, TrackState::tracking) << s.result.reason;
  EXPECT_LT(dist(s.result.centre_px, linear(30)), 0.3);
  // The stale box alone would be ~45 px off.
  ASSERT_GT(dist(linear(15), linear(30)), 40);
  // The same frame again changes nothing; the next one continues.
  EXPECT_EQ(tracker.track(ring.newest()).frame_id, 30u);
  ring.push(scene.frame(linear(31), 31), 31 * kFrameNs, 31);
  EXPECT_LT(dist(tracker.track(ring.newest()).centre_px, linear(31)), 0.3);
  // By stamp: the frame nearest 0.5 s.
  Tracker by_stamp;
  const Selection t = by_stamp.select_at_stamp(ring, box_at(linear(15), 60, 60), 500'000'000);
  ASSERT_TRUE(t.accepted) << t.reason;
  EXPECT_EQ(t.template_frame_id, 15u);
  EXPECT_LT(dist(t.result.centre_px, linear(31)), 0.3);
}

/// Runs an occlusion: the target moves at `v` px/frame, is painted over by `paint` for frames
/// [occ_begin, occ_end), and reappears where its motion has taken it.
struct OcclusionRun {
  int lost_at = -1, reacquired_at = -1;
  int tracking_while_occluded = 0;
  double error_after = 1e9;
};

OcclusionRun occlude(const std::function<void(cv::Mat&, cv::Point2d)>& paint) {
  const TargetScene scene;
  FrameRing ring;
  Tracker tracker;
  auto pos = [](int i) { return cv::Point2d(180 + 1.5 * i, 200 + 0.6 * i); };
  ring.push(scene.frame(pos(0), 0), 0, 0);
  EXPECT_TRUE(tracker.select(ring, box_at(pos(0), 60, 60), 0).accepted);
  const int occ_begin = 20, occ_end = 80;  // 60 frames: 2 s at 30 Hz
  OcclusionRun run;
  for (int i = 1; i < 120; ++i) {
    cv::Mat f = scene.frame(pos(i), i);
    if (i >= occ_begin && i < occ_end) paint(f, pos(i));
    ring.push(f, i * kFrameNs, i);
    const TrackResult r = tracker.track(ring.newest());
    if (i < occ_begin) {
      EXPECT_EQ(r.state, TrackState::tracking) << "frame " << i << ": " << r.reason;
    } else if (i < occ_end) {
      if (r.state == TrackState::tracking) ++run.tracking_while_occluded;
      if (r.state == TrackState::lost && run.lost_at < 0) run.lost_at = i;
    } else if (r.state == TrackState::tracking) {
      if (run.reacquired_at < 0) run.reacquired_at = i;
      run.error_after = dist(r.centre_px, pos(i));
    } else {
      EXPECT_LT(run.reacquired_at, 0) << "lost again at frame " << i << ": " << r.reason;
      EXPECT_FALSE(r.reason.empty());
    }
  }
  return run;
}

TEST(Tracker, OcclusionByAFlatPatchIsLostThenReacquiredWhereTheTargetReappears) {
  const OcclusionRun run = occlude([](cv::Mat& f, cv::Point2d c) {
    cv::rectangle(f, box_at(c, 90, 90), cv::Scalar(128), cv::FILLED);
  });
  EXPECT_EQ(run.tracking_while_occluded, 0);
  EXPECT_GE(run.lost_at, 20);
  EXPECT_LE(run.lost_at, 20 + 6);  // coast_frames = 5
  EXPECT_GE(run.reacquired_at, 80);
  EXPECT_LE(run.reacquired_at, 83);
  EXPECT_LT(run.error_after, 0.5);
}

TEST(Tracker, OcclusionByAnotherTextureMovingWithTheTargetIsNotAWrongLock) {
  // The occluder moves exactly as the target did, so the features' motion alone cannot tell them
  // apart: the appearance check must.
  const cv::Mat other = texture(cv::Size(90, 90), 99);
  const OcclusionRun run = occlude([&](cv::Mat& f, cv::Point2d c) {
    other.copyTo(f(cv::Rect(cvRound(c.x) - 45, cvRound(c.y) - 45, 90, 90)));
  });
  EXPECT_EQ(run.tracking_while_occluded, 0);
  EXPECT_LE(run.lost_at, 20 + 6);
  EXPECT_GE(run.reacquired_at, 80);
  EXPECT_LE(run.reacquired_at, 83);
  EXPECT_LT(run.error_after, 0.5);
}

TEST(Tracker, RejectsBadSelectionsWithReasonsAndKeepsTheCurrentTarget) {
  const TargetScene scene;
  FrameRing ring;
  ring.push(scene.frame(linear(0), 0), 0, 0);
  Tracker tracker;
  ASSERT_TRUE(tracker.select(ring, box_at(linear(0), 60, 60), 0).accepted);

  const Selection outside = tracker.select(ring, {700, 100, 40, 40}, 0);
  EXPECT_FALSE(outside.accepted);
  EXPECT_NE(outside.reason.find("outside"), std::string::npos) << outside.reason;

  const Selection small = tracker.select(ring, {300, 200, 6, 20}, 0);
  EXPECT_FALSE(small.accepted);
  EXPECT_NE(small.reason.find("too small"), std::string::npos) << small.reason;

  const Selection clipped_small = tracker.select(ring, {636, 200, 40, 40}, 0);  // 4 px inside
  EXPECT_FALSE(clipped_small.accepted);
  EXPECT_NE(clipped_small.reason.find("too small"), std::string::npos) << clipped_small.reason;

  // A flat grey box with sensor noise: no texture.
  cv::Mat flat = scene.frame(linear(0), 1);
  cv::rectangle(flat, cv::Rect(400, 300, 80, 80), cv::Scalar(128), cv::FILLED);
  testing::add_noise(flat, 2.0, 5);
  ring.push(flat, kFrameNs, 1);
  const Selection featureless = tracker.select(ring, {410, 310, 60, 60}, 1);
  EXPECT_FALSE(featureless.accepted);
  EXPECT_NE(featureless.reason.find("featureless"), std::string::npos) << featureless.reason;

  // A smooth ramp has texture (grey-level spread) but no corners.
  cv::Mat ramp = flat.clone();
  for (int x = 0; x < 80; ++x) ramp(cv::Rect(400 + x, 300, 1, 80)).setTo(60 + 2 * x);
  ring.push(ramp, 2 * kFrameNs, 2);
  const Selection no_corners = tracker.select(ring, {410, 310, 60, 60}, 2);
  EXPECT_FALSE(no_corners.accepted);
  EXPECT_NE(no_corners.reason.find("corners"), std::string::npos) << no_corners.reason;

  const Selection gone = tracker.select(ring, box_at(linear(0), 60, 60), 77);
  EXPECT_FALSE(gone.accepted);
  EXPECT_NE(gone.reason.find("not in the ring"), std::string::npos) << gone.reason;

  const Selection late = tracker.select_at_stamp(ring, box_at(linear(0), 60, 60), 5'000'000'000);
  EXPECT_FALSE(late.accepted);
  EXPECT_NE(late.reason.find("no frame at"), std::string::npos) << late.reason;

  const Selection nan = tracker.select(ring, {NAN, 0, 10, 10}, 0);
  EXPECT_FALSE(nan.accepted);

  // The target selected first is still tracked.
  EXPECT_EQ(tracker.state(), TrackState::tracking);
  EXPECT_EQ(tracker.last().frame_id, 0u);

  // A box partly outside is clipped to the image.
  const Selection edge = tracker.select(ring, {600, 100, 60, 60}, 0);
  ASSERT_TRUE(edge.accepted) << edge.reason;
  EXPECT_EQ(edge.box_px.width, 40);
}

TEST(Tracker, ReleaseStopsTracking) {
  const TargetScene scene;
  FrameRing ring;
  ring.push(scene.frame(linear(0), 0), 0, 0);
  Tracker tracker;
  EXPECT_EQ(tracker.track(ring.newest()).state, TrackState::idle);
  ASSERT_TRUE(tracker.select(ring, box_at(linear(0), 60, 60), 0).accepted);
  tracker.release();
  EXPECT_EQ(tracker.state(), TrackState::idle);
  ring.push(scene.frame(linear(1), 1), kFrameNs, 1);
  const TrackResult r = tracker.track(ring.newest());
  EXPECT_EQ(r.state, TrackState::idle);
  EXPECT_FALSE(r.valid());
  EXPECT_FALSE(r.reason.empty());
}

}  // namespace
}  // namespace vireo::tracking
