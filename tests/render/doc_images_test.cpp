// Writes the documentation's screenshots (docs/img) when VIREO_WRITE_DOC_IMAGES=DIR is set;
// otherwise only checks that the scenes render.
#include "render/omni_renderer.h"
#include "render/pinhole_renderer.h"
#include "render/scenes.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <string>

namespace vireo::render {
namespace {

using geometry::rad;
using geometry::Vec3;

void write(const std::string& name, const cv::Mat& img) {
  const char* dir = std::getenv("VIREO_WRITE_DOC_IMAGES");
  ASSERT_FALSE(img.empty());
  if (dir == nullptr || *dir == 0) return;
  const std::string path = std::string(dir) + "/" + name;
  ASSERT_TRUE(cv::imwrite(path, img, {cv::IMWRITE_PNG_COMPRESSION, 9})) << path;
}

RenderState state_at(const geometry::Pose& world_T_camera, std::uint64_t seed) {
  RenderState s;
  s.world_T_camera = world_T_camera;
  s.noise_seed = seed;
  return s;
}

TEST(DocImages, EachCamera) {
  const World world(WorldConfig{});
  const OmniRenderer omni(testing::omni_camera(), world, testing::omni_rig());
  write("omni.png",
        omni.render(state_at(testing::pose({30, -40, -40}, {rad(8), rad(-5), rad(30)}), 1)));
  write("omni-mask.png", omni.mask());

  const PinholeRenderer stereo(testing::stereo_camera(), world);
  const geometry::Vec3 p(12, 7, -4);
  const geometry::EulerZyx e{rad(2), rad(1), rad(20)};
  write("stereo-left.png",
        stereo.render(
            state_at(testing::pose(p, e, testing::body_R_down_camera(), {0, -0.05, 0.1}), 2)));
  write("stereo-right.png",
        stereo.render(
            state_at(testing::pose(p, e, testing::body_R_down_camera(), {0, 0.05, 0.1}), 3)));

  const PinholeRenderer track(testing::tracking_camera(), world);
  RenderState s = state_at(
      testing::pose({-40, 0, -25}, {0, 0, rad(10)}, testing::body_R_forward_camera(rad(30))), 4);
  const geometry::Mat3 r = geometry::rotation_from_euler({0, 0, rad(10)});
  s.targets.push_back({Target::Kind::van, Vec3(-40, 0, 0) + r * Vec3(42, 2, 0), rad(40)});
  s.targets.push_back({Target::Kind::ground_mark, Vec3(-40, 0, 0) + r * Vec3(38, -6, 0), 0});
  write("tracking.png", track.render(s));

  // The tracking camera towards the horizon, and the omni camera under a low sun and more cloud.
  write("tracking-horizon.png",
        track.render(state_at(
            testing::pose({0, 0, -60}, {0, 0, rad(100)}, testing::body_R_forward_camera(rad(8))),
            5)));
  WorldConfig low;
  low.sun_elevation_rad = 0.22;
  low.sun_azimuth_rad = 0.4;
  low.cloud_cover = 0.45;
  low.hills_max_elevation_rad = 0.05;
  const World evening(low);
  const OmniRenderer omni2(testing::omni_camera(), evening, testing::omni_rig());
  write("omni-low-sun.png",
        omni2.render(state_at(testing::pose({200, 100, -25}, {rad(-12), rad(6), rad(-60)}), 6)));
}

}  // namespace
}  // namespace vireo::render
