// The rig from two sensor.yaml calibrations: the simulator's rectified pair, load errors, and
// OpenCV rectification of a pair that is not rectified.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "io/sources.h"
#include "sim/rig.h"
#include "sim/source.h"
#include "stereo/rig.h"

namespace vireo::stereo {
namespace {

std::pair<sensor::CameraInfo, sensor::CameraInfo> sim_pair() {
  const auto cams = sim::default_rig(sim::RigParams{}, sim::PanTiltParams{});
  return {sim::camera_info(cams[1], {}, {}), sim::camera_info(cams[2], {}, {})};
}

TEST(StereoRig, SimulatorPairIsRectifiedWithItsBaseline) {
  auto [l, r] = sim_pair();
  auto rig = make_rig(l, r);
  ASSERT_TRUE(rig.ok()) << rig.error();
  EXPECT_FALSE(rig->needs_rectification);
  EXPECT_NEAR(rig->baseline_m, 0.10, 1e-12);
  EXPECT_NEAR(rig->left_T_right.translation().x(), 0.10, 1e-12);
  EXPECT_NEAR(rig->camera.fu, 160 / std::tan(M_PI / 6), 1e-9);
  EXPECT_TRUE(rig->body_T_left.isApprox(l.body_T_sensor));
  cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar(10, 20, 30)), gl, gr;
  rig->rectify(bgr, bgr, gl, gr);
  EXPECT_EQ(gl.type(), CV_8UC1);
  EXPECT_EQ(gl.size(), bgr.size());
}

TEST(StereoRig, BadCalibrationsFailAtLoadNamingTheField) {
  auto [l, r] = sim_pair();
  sensor::CameraInfo same = l;
  same.name = "cam_right";
  auto rig = make_rig(l, same);
  ASSERT_FALSE(rig.ok());
  EXPECT_NE(rig.error().find("baseline"), std::string::npos) << rig.error();
  sensor::CameraInfo big = r;
  big.width = 640;
  big.height = 480;
  rig = make_rig(l, big);
  ASSERT_FALSE(rig.ok());
  EXPECT_NE(rig.error().find("resolution 640x480"), std::string::npos) << rig.error();
  sensor::CameraInfo three = r;
  three.intrinsics = {1, 2, 3};
  rig = make_rig(l, three);
  ASSERT_FALSE(rig.ok());
  EXPECT_NE(rig.error().find("intrinsics"), std::string::npos) << rig.error();
  rig = make_rig(r, l);  // swapped
  ASSERT_FALSE(rig.ok());
  EXPECT_NE(rig.error().find("left of"), std::string::npos) << rig.error();
}

TEST(StereoRig, UnrectifiedPairGetsOpenCvRectification) {
  auto [l, r] = sim_pair();
  r.body_T_sensor.rotate(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY()));  // toed in
  r.distortion_coefficients = {-0.05, 0.01, 0, 0};
  auto rig = make_rig(l, r);
  ASSERT_TRUE(rig.ok()) << rig.error();
  EXPECT_TRUE(rig->needs_rectification);
  EXPECT_NEAR(rig->baseline_m, 0.10, 1e-6);
  EXPECT_EQ(rig->map_left_x.size(), cv::Size(320, 240));
  // A point seen by both cameras lands on the same row of both rectified images.
  const Eigen::Vector3d p_left(0.3, -0.2, 3.0);
  const Eigen::Vector3d p_rect = rig->body_T_left.inverse() * (l.body_T_sensor * p_left);
  const Eigen::Vector3d p_rect_right = p_rect - Eigen::Vector3d(rig->baseline_m, 0, 0);
  const auto ul = rig->camera.project(p_rect), ur = rig->camera.project(p_rect_right);
  ASSERT_TRUE(ul && ur);
  EXPECT_NEAR(ul->y(), ur->y(), 1e-9);
  EXPECT_NEAR(ul->x() - ur->x(), rig->fb() / p_rect.z(), 1e-9);
  // And the map sends that rectified right pixel back to where the raw right camera sees it.
  const auto raw_cam = r.pinhole();
  const Eigen::Vector3d p_right = r.body_T_sensor.inverse() * (l.body_T_sensor * p_left);
  const Eigen::Vector2d m = (p_right.head<2>() / p_right.z());
  const Eigen::Vector2d md = camera::distort(m, raw_cam.k1, raw_cam.k2, raw_cam.p1, raw_cam.p2);
  const double raw_u = raw_cam.fu * md.x() + raw_cam.cu;
  const int iu = static_cast<int>(std::round(ur->x())), iv = static_cast<int>(std::round(ur->y()));
  EXPECT_NEAR(rig->map_right_x.at<float>(iv, iu), raw_u, 2.0);
}

}  // namespace
}  // namespace vireo::stereo
