// Stereo calibration against exact truth: the simulator's down-looking pair (320x240, 60 degree
// field of view, 0.10 m baseline) sees boards rendered at known poses; the files written read
// back through io and stereo::make_rig to the same baseline.
#include <gtest/gtest.h>

#include <cmath>

#include "calibrate/sensor.h"
#include "calibrate/stereo.h"
#include "calibrate/synthetic.h"
#include "io/dataset.h"
#include "sim/rig.h"
#include "stereo/rig.h"

namespace vireo::calibrate {
namespace {

const Board kBoard{8, 6, 0.04};
constexpr double kBaselineM = 0.10;

struct Pair {
  camera::PinholeCamera truth = camera::pinhole_from_fov(320, 240, geometry::rad(60));
  std::vector<StereoView> views;
  int missed = 0;
  Pair() {
    geometry::Pose right_T_left = geometry::Pose::Identity();
    right_T_left.translation() = geometry::Vec3(-kBaselineM, 0, 0);
    const auto poses = test::stereo_poses(kBoard);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const cv::Mat l = test::render_board(truth, kBoard, poses[i], 100 + i);
      const cv::Mat r = test::render_board(truth, kBoard, right_T_left * poses[i], 200 + i);
      auto cl = find_board(l, kBoard), cr = find_board(r, kBoard);
      if (cl && cr) {
        views.push_back({{"left_" + std::to_string(i), *cl}, {"right_" + std::to_string(i), *cr}});
      } else {
        ++missed;
        std::printf("pair %zu: board found left %d, right %d\n", i, cl.ok(), cr.ok());
      }
    }
  }
};

const Pair& pair() {
  static const Pair p;
  return p;
}

// ctest runs every TEST in its own process: only this one renders the boards.
TEST(StereoCalibration, RecoversBaselineAndFocalLengths) {
  EXPECT_EQ(pair().missed, 0);
  ASSERT_EQ(pair().views.size(), 20u);
  auto result = calibrate_stereo(pair().views, kBoard, {320, 240});
  ASSERT_TRUE(result.ok()) << result.error();
  const StereoCalibration& c = *result;
  const camera::PinholeCamera& t = pair().truth;
  const Eigen::Vector3d b = c.left_T_right.translation();
  std::printf("truth: fu %.3f cu %.2f cv %.2f baseline %.4f m\n", t.fu, t.cu, t.cv, kBaselineM);
  std::printf(
      "found: left fu %.3f fv %.3f cu %.2f cv %.2f | right fu %.3f fv %.3f | baseline "
      "%.5f m (%.5f, %.5f, %.5f), rotation %.4f deg, RMS %.4f px\n",
      c.left.fu, c.left.fv, c.left.cu, c.left.cv, c.right.fu, c.right.fv, c.baseline_m, b.x(),
      b.y(), b.z(), geometry::deg(Eigen::AngleAxisd(c.left_T_right.linear()).angle()), c.rms_px);
  // Measured (20 pairs): baseline 0.07 %, focal lengths 0.2 %, principal points 0.5 px,
  // rotation 0.04 deg, RMS 0.10 px.
  EXPECT_NEAR(c.baseline_m, kBaselineM, 0.01 * kBaselineM);
  EXPECT_GT(b.x(), 0.99 * kBaselineM);  // the right camera at +x of the left one
  for (const camera::PinholeCamera* m : {&c.left, &c.right}) {
    EXPECT_NEAR(m->fu, t.fu, 0.01 * t.fu);
    EXPECT_NEAR(m->fv, t.fv, 0.01 * t.fv);
    EXPECT_NEAR(m->cu, t.cu, 1.0);
    EXPECT_NEAR(m->cv, t.cv, 1.0);
  }
  EXPECT_LT(geometry::deg(Eigen::AngleAxisd(c.left_T_right.linear()).angle()), 0.2);
  EXPECT_LT(c.rms_px, 0.2);
  EXPECT_EQ(c.used.front(), "left_0 + right_0");
}

TEST(StereoCalibration, FilesReadBackToTheSameRig) {
  StereoCalibration c;  // calibrate_stereo's output, with every field set
  c.left = c.right = camera::pinhole_from_fov(320, 240, geometry::rad(60));
  c.right.fu += 1.25;
  c.right.k1 = -0.0123;
  c.right.p2 = 1e-4;
  c.left_T_right.rotate(Eigen::AngleAxisd(0.01, Eigen::Vector3d(0.3, 1, 0.2).normalized()));
  c.left_T_right.translation() = geometry::Vec3(0.1001, 0.0005, -0.0012);
  c.baseline_m = c.left_T_right.translation().norm();
  SensorExtras left;
  left.rate_hz = 15;
  left.body_T_sensor.translate(geometry::Vec3(0.05, -0.05, 0.2));
  left.body_T_sensor.rotate(sim::down_looking_R());
  SensorExtras right = left;
  right.body_T_sensor = left.body_T_sensor * c.left_T_right;
  auto pl = io::parse_sensor_yaml(sensor_yaml_text(pinhole_camera_info(c.left, left)), "left");
  auto pr = io::parse_sensor_yaml(sensor_yaml_text(pinhole_camera_info(c.right, right)), "right");
  ASSERT_TRUE(pl.ok()) << pl.error();
  ASSERT_TRUE(pr.ok()) << pr.error();
  EXPECT_EQ(pl->camera.pinhole().fu, c.left.fu);
  EXPECT_EQ(pr->camera.pinhole().k1, c.right.k1);
  pl->camera.name = "cam_left";
  pr->camera.name = "cam_right";
  auto rig = stereo::make_rig(pl->camera, pr->camera);
  ASSERT_TRUE(rig.ok()) << rig.error();
  EXPECT_NEAR(rig->baseline_m, c.baseline_m, 1e-12);
  EXPECT_TRUE(rig->left_T_right.isApprox(c.left_T_right, 1e-12));
  EXPECT_TRUE(rig->needs_rectification);  // different K, distortion, rotated
}

TEST(StereoCalibration, TooFewPairsIsAnError) {
  const View v{"l.png", std::vector<cv::Point2d>(kBoard.corners(), cv::Point2d(1, 2))};
  const std::vector<StereoView> three(3, StereoView{v, v});
  auto r = calibrate_stereo(three, kBoard, {320, 240});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "stereo: 3 pairs with the board in both images, need at least 4");
}

}  // namespace
}  // namespace vireo::calibrate
