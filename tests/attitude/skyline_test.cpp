// Skyline roll/pitch on frames painted by an independent renderer (other colours, textures and
// noise than vireo::render's), and the frames that must not give a number.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <limits>

#include "attitude/compass.h"
#include "attitude/skyline.h"
#include "attitude/synthetic.h"

namespace vireo::attitude {
namespace {

using geometry::rad;

constexpr double kInner = 40, kRim = 235;

struct Case {
  int scheme;
  double roll_deg, pitch_deg, yaw_deg;
};

class PaintedSkyline : public ::testing::TestWithParam<Case> {};

TEST_P(PaintedSkyline, GivesTheTrueRollAndPitch) {
  const Case c = GetParam();
  const camera::OmniCamera cam = camera::paper_omni_camera();
  const cv::Mat mask = test::ring_mask(cam, kInner, kRim, 4);
  const SkylineAttitude sky(cam, geometry::Pose::Identity(), mask);
  const geometry::EulerZyx e{rad(c.roll_deg), rad(c.pitch_deg), rad(c.yaw_deg)};
  const cv::Mat img = test::paint_omni(cam, geometry::rotation_from_euler(e),
                                       test::scheme_painter(c.scheme), kInner, kRim, 3.0, 7);
  const SkylineEstimate s = sky.estimate(img);
  ASSERT_TRUE(s.valid) << s.reason;
  EXPECT_NEAR(geometry::deg(s.roll_rad), c.roll_deg, 0.1);
  EXPECT_NEAR(geometry::deg(s.pitch_rad), c.pitch_deg, 0.1);
  EXPECT_GE(s.points_used, 150);
  EXPECT_LT(s.residual_rad, rad(0.15));
  EXPECT_TRUE(s.has_ellipse);
  EXPECT_LE(s.skyline_px.size(), 64u);
  EXPECT_GE(s.skyline_px.size(), 32u);
  // The overlay points are skyline points: each lifts to the horizon (within 0.3 deg).
  const Eigen::Matrix3d world_R = geometry::rotation_from_euler(e);
  for (const auto& p : s.skyline_px) {
    const auto d = cam.lift(p.cast<double>());
    ASSERT_TRUE(d);
    EXPECT_NEAR((world_R * *d).z(), 0, rad(0.3));
  }
}

INSTANTIATE_TEST_SUITE_P(Attitudes, PaintedSkyline,
                         ::testing::Values(Case{0, 0, 0, 0}, Case{0, 20, -5, 30},
                                           Case{0, -12, 14, 200}, Case{1, 25, 0, 90},
                                           Case{1, -7, -15, 10}, Case{1, 3, 9, 300}));

TEST(PaintedSkyline, CameraMountedRotatedOnTheBodyUsesTBs) {
  // The camera yawed 90 deg and tilted 3 deg on the body: the estimate is the body's attitude.
  const camera::OmniCamera cam = camera::paper_omni_camera();
  geometry::Pose body_T_camera = geometry::Pose::Identity();
  body_T_camera.linear() = geometry::rotation_from_euler({rad(3), 0, rad(90)});
  const SkylineAttitude sky(cam, body_T_camera, cv::Mat());
  const geometry::EulerZyx body{rad(10), rad(-6), rad(45)};
  const geometry::Mat3 world_R_camera =
      geometry::rotation_from_euler(body) * body_T_camera.linear();
  const cv::Mat img =
      test::paint_omni(cam, world_R_camera, test::scheme_painter(0), kInner, kRim, 2.0, 3);
  const SkylineEstimate s = sky.estimate(img);
  ASSERT_TRUE(s.valid) << s.reason;
  EXPECT_NEAR(geometry::deg(s.roll_rad), 10, 0.1);
  EXPECT_NEAR(geometry::deg(s.pitch_rad), -6, 0.1);
}

// ---- Frames that cannot give a trustworthy answer: valid = false, a reason, no number. ----

void expect_refused(const SkylineEstimate& s, const std::string& what) {
  EXPECT_FALSE(s.valid) << what;
  EXPECT_FALSE(s.reason.empty()) << what;
  EXPECT_EQ(s.roll_rad, 0) << what;
  EXPECT_EQ(s.pitch_rad, 0) << what;
}

class BadFrames : public ::testing::Test {
 protected:
  camera::OmniCamera cam = camera::paper_omni_camera();
  cv::Mat mask = test::ring_mask(cam, kInner, kRim, 4);
};

TEST_F(BadFrames, BlackFrame) {
  const SkylineAttitude sky(cam, geometry::Pose::Identity(), mask);
  const SkylineEstimate s = sky.estimate(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0)));
  expect_refused(s, "black");
  EXPECT_NE(s.reason.find("too dark"), std::string::npos) << s.reason;
  VisualCompass c(cam, geometry::Pose::Identity(), mask);
  const CompassEstimate ce = c.update(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0)));
  EXPECT_FALSE(ce.valid);
  EXPECT_EQ(ce.yaw_rad, 0);
  EXPECT_NE(ce.reason.find("no texture"), std::string::npos) << ce.reason;
}

TEST_F(BadFrames, WhiteOverexposedFrame) {
  const SkylineAttitude sky(cam, geometry::Pose::Identity(), mask);
  cv::Mat white(480, 640, CV_8UC3, cv::Scalar::all(255));
  const SkylineEstimate s = sky.estimate(white);
  expect_refused(s, "white");
  EXPECT_NE(s.reason.find("overexposed"), std::string::npos) << s.reason;
  // A real frame blown out: the sky clipped to white and the ground to near-white.
  const cv::Mat img = test::paint_omni(cam, Eigen::Matrix3d::Identity(), test::scheme_painter(0),
                                       kInner, kRim, 2.0, 1);
  cv::Mat blown;
  img.convertTo(blown, -1, 6.0, 40);
  expect_refused(sky.estimate(blown), "blown out");
}

TEST_F(BadFrames, NoSkylineAllGround) {
  const SkylineAttitude sky(cam, geometry::Pose::Identity(), mask);
  const test::Painter ground = [](const Eigen::Vector3d& d) {
    return Eigen::Vector3d(50 + 10 * std::sin(20 * d.x()), 100 + 10 * std::sin(17 * d.y()), 85);
  };
  const cv::Mat img =
      test::paint_omni(cam, Eigen::Matrix3d::Identity(), ground, kInner, kRim, 3.0, 2);
  const SkylineEstimate s = sky.estimate(img);
  expect_refused(s, "all ground");
  EXPECT_NE(s.reason.find("skyline"), std::string::npos) << s.reason;
}

TEST_F(BadFrames, NoSkylineAllSky) {
  const SkylineAttitude sky(cam, geometry::Pose::Identity(), mask);
  const test::Painter sky_only = [](const Eigen::Vector3d&) {
    return Eigen::Vector3d(220, 180, 150);
  };
  const cv::Mat img =
      test::paint_omni(cam, Eigen::Matrix3d::Identity(), sky_only, kInner, kRim, 3.0, 2);
  expect_refused(sky.estimate(img), "all sky");
}

TEST_F(BadFrames, NanCalibration) {
  const cv::Mat img = test::paint_omni(cam, Eigen::Matrix3d::Identity(), test::scheme_painter(0),
                                       kInner, kRim, 2.0, 1);
  for (int field = 0; field < 4; ++field) {
    camera::OmniCamera bad = cam;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    (field == 0 ? bad.xi : field == 1 ? bad.fu : field == 2 ? bad.cv : bad.k1) = nan;
    const SkylineAttitude sky(bad, geometry::Pose::Identity(), mask);
    const SkylineEstimate s = sky.estimate(img);
    expect_refused(s, "nan field " + std::to_string(field));
    EXPECT_NE(s.reason.find("calibration"), std::string::npos) << s.reason;
    VisualCompass c(bad, geometry::Pose::Identity(), mask);
    const CompassEstimate ce = c.update(img);
    EXPECT_FALSE(ce.valid);
    EXPECT_NE(ce.reason.find("calibration"), std::string::npos) << ce.reason;
  }
  geometry::Pose nan_pose = geometry::Pose::Identity();
  nan_pose.linear()(0, 1) = std::numeric_limits<double>::quiet_NaN();
  expect_refused(SkylineAttitude(cam, nan_pose, mask).estimate(img), "nan T_BS");
  EXPECT_FALSE(VisualCompass(cam, nan_pose, mask).update(img).valid);
}

TEST_F(BadFrames, MaskThatHidesEverything) {
  const cv::Mat img = test::paint_omni(cam, Eigen::Matrix3d::Identity(), test::scheme_painter(0),
                                       kInner, kRim, 2.0, 1);
  const cv::Mat zero(480, 640, CV_8UC1, cv::Scalar(0));
  const SkylineEstimate s = SkylineAttitude(cam, geometry::Pose::Identity(), zero).estimate(img);
  expect_refused(s, "zero mask");
  EXPECT_NE(s.reason.find("mask"), std::string::npos) << s.reason;
  VisualCompass c(cam, geometry::Pose::Identity(), zero);
  const CompassEstimate ce = c.update(img);
  EXPECT_FALSE(ce.valid);
  EXPECT_NE(ce.reason.find("usable"), std::string::npos) << ce.reason;
  // A mask that leaves only a sliver of the ring: too little of the horizon to trust.
  cv::Mat sliver = zero.clone();
  sliver(cv::Rect(440, 200, 60, 80)).setTo(255);
  expect_refused(SkylineAttitude(cam, geometry::Pose::Identity(), sliver).estimate(img), "sliver");
}

TEST_F(BadFrames, WrongImageSizeOrType) {
  const SkylineAttitude sky(cam, geometry::Pose::Identity(), mask);
  expect_refused(sky.estimate(cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(90))), "small");
  expect_refused(sky.estimate(cv::Mat(480, 640, CV_8UC1, cv::Scalar::all(90))), "grey");
  expect_refused(sky.estimate(cv::Mat()), "empty");
}

}  // namespace
}  // namespace vireo::attitude
