// StereoHeight on rendered simulator frames (true height and tilt known) and on bad input: black,
// textureless, missing or wrongly sized frames give valid = false and a reason.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <random>

#include "io/sources.h"
#include "render/pinhole_renderer.h"
#include "sim/rig.h"
#include "sim/source.h"
#include "stereo/height.h"

namespace vireo::stereo {
namespace {

struct SimPair {
  cv::Mat left, right;
  double camera_height_m = 0, body_height_m = 0;
};

const render::World& world() {
  static const render::World w(render::WorldConfig{});
  return w;
}

/// The simulator's stereo pair rendered with the body origin at `height_m` above the ground,
/// tilted by roll and pitch (yaw 30 deg).
SimPair render_pair(double height_m, double roll_deg, double pitch_deg,
                    std::optional<StereoRig>& rig) {
  const auto cams = sim::default_rig(sim::RigParams{}, sim::PanTiltParams{});
  auto r = make_rig(sim::camera_info(cams[1], {}, {}), sim::camera_info(cams[2], {}, {}));
  EXPECT_TRUE(r.ok());
  rig = *r;
  geometry::Pose world_T_body = geometry::Pose::Identity();
  world_T_body.translate(geometry::Vec3(3, -2, -height_m));
  world_T_body.rotate(geometry::rotation_from_euler(
      {geometry::rad(roll_deg), geometry::rad(pitch_deg), geometry::rad(30)}));
  SimPair p;
  for (int side = 1; side <= 2; ++side) {
    const render::PinholeRenderer renderer(cams[side].pinhole, world());
    render::RenderState st;
    st.world_T_camera = world_T_body * cams[side].body_T_sensor;
    st.noise_seed = static_cast<std::uint64_t>(side);
    (side == 1 ? p.left : p.right) = renderer.render(st);
    if (side == 1) p.camera_height_m = -st.world_T_camera.translation().z();
  }
  p.body_height_m = height_m;
  return p;
}

TEST(StereoHeight, MeasuresTheHeightOfSimulatedGround) {
  struct Case {
    double h, roll, pitch;
  };
  for (const Case c :
       {Case{1.5, 0, 0}, Case{4, 0, 0}, Case{8, 0, 0}, Case{3, 15, -10}, Case{6, -8, 20}}) {
    const double h = c.h;
    std::optional<StereoRig> rig;
    const SimPair p = render_pair(h, c.roll, c.pitch, rig);
    ASSERT_FALSE(p.left.empty());
    StereoHeight est(*rig);
    const HeightEstimate e = est.estimate(p.left, p.right);
    ASSERT_TRUE(e.valid) << e.reason;
    // sigma_Z = Z^2 sigma_d / (f b) per point at sigma_d ~ 0.1 px, averaged over the inliers.
    EXPECT_NEAR(e.height_m, p.camera_height_m, 0.01 * p.camera_height_m) << h;
    EXPECT_NEAR(e.body_height_m, p.body_height_m, 0.01 * p.body_height_m) << h;
    EXPECT_GT(e.inliers, 60);
    // The ground normal in the body is the vertical: body_R_world * (0, 0, 1).
    const geometry::Mat3 world_R_body = geometry::rotation_from_euler(
        {geometry::rad(c.roll), geometry::rad(c.pitch), geometry::rad(30)});
    const geometry::Vec3 down_body = world_R_body.transpose() * geometry::Vec3::UnitZ();
    EXPECT_LT(std::acos(std::min(1.0, e.normal_body.dot(down_body))), geometry::rad(1)) << h;
    EXPECT_LT(e.residual_m, 0.02 * h * h);
    EXPECT_TRUE(e.reason.empty());
  }
}

TEST(StereoHeight, BadInputIsInvalidWithAReason) {
  std::optional<StereoRig> rig;
  const SimPair p = render_pair(3, 0, 0, rig);
  StereoHeight est(*rig);
  const cv::Mat black(240, 320, CV_8UC3, cv::Scalar(0, 0, 0));
  HeightEstimate e = est.estimate(black, black);
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(e.reason, "stereo: 0 matches (0/0 corners), need 15");

  // Textureless: a uniform grey with the cameras' noise (sigma 2 grey levels).
  cv::Mat grey(240, 320, CV_8UC3, cv::Scalar(120, 120, 120)), noisy_l, noisy_r;
  cv::Mat n1(240, 320, CV_8UC3), n2(240, 320, CV_8UC3);
  cv::randn(n1, 0, 2);
  cv::randn(n2, 0, 2);
  cv::add(grey, n1, noisy_l);
  cv::add(grey, n2, noisy_r);
  e = est.estimate(noisy_l, noisy_r);
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.reason.find("stereo:"), std::string::npos);
  EXPECT_EQ(e.height_m, 0);

  e = est.estimate(p.left, cv::Mat());
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(e.reason, "stereo: no right image");
  cv::Mat small;
  cv::resize(p.right, small, cv::Size(160, 120));
  e = est.estimate(p.left, small);
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(e.reason, "stereo: right image 160x120x3, need 320x240 8-bit grey or BGR");

  // The same pair is fine, and the estimator recovers after bad frames.
  e = est.estimate(p.left, p.right);
  EXPECT_TRUE(e.valid) << e.reason;
}

}  // namespace
}  // namespace vireo::stereo
