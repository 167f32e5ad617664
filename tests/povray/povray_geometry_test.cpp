// POV-Ray draws known world points where the Vireo camera models of the POV-Ray datasets'
// sensor.yaml put them (within 1 px): the proof that the sensor.yaml files describe the renders.
// Small self-lit spheres at known positions, their intensity centroids in the render against
// OmniCamera::project / PinholeCamera::project of the same CameraInfo that the dataset tool
// writes (read back through sensor.yaml).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "io/dataset.h"
#include "povray/pov_render.h"
#include "povray/pov_scene.h"

namespace {

using namespace vireo;
using geometry::Vec3;
namespace fs = std::filesystem;

constexpr int kSupersample = 3;  // sub-pixel sphere edges, as the dataset's stereo renders

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("vireo-povray-geometry-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

geometry::Pose body_pose() {
  geometry::Pose p = geometry::Pose::Identity();
  p.linear() =
      geometry::rotation_from_euler({geometry::rad(10), geometry::rad(-6), geometry::rad(35)});
  p.translation() = Vec3(3, -2, -12);
  return p;
}

// The camera as a dataset reader sees it: through the sensor.yaml text.
sensor::CameraInfo through_yaml(const sensor::CameraInfo& written) {
  auto parsed = io::parse_sensor_yaml(io::sensor_yaml(written), "sensor.yaml");
  EXPECT_TRUE(parsed) << parsed.error();
  sensor::CameraInfo c = parsed->camera;
  c.name = written.name;
  return c;
}

// A black world lit only by the markers.
const char* const kBlackWorld =
    "#version 3.7;\nglobal_settings { assumed_gamma 1.0 ambient_light rgb 1 }\n"
    "background { rgb 0 }\n";

// A self-lit sphere at `world_ned` whose radius subtends `angle_rad` from `eye_ned`.
std::string marker(const Vec3& world_ned, const Vec3& eye_ned, double angle_rad) {
  char radius[32];
  std::snprintf(radius, sizeof radius, "%.9g", angle_rad * (world_ned - eye_ned).norm());
  std::string s = "sphere { ";
  s += povray::pov_vector(povray::pov_from_ned(world_ned));
  s += ", ";
  s += radius;
  s += " pigment { rgb 1 } finish { ambient 1 diffuse 0 } no_shadow transform { WorldTransform } "
       "}\n";
  return s;
}

cv::Mat render_one(const fs::path& dir, const std::string& inc, const povray::PovView& view,
                   int width, int height) {
  std::ofstream(dir / "markers.inc") << inc;
  povray::RenderOptions ro;
  ro.jobs = 1;
  ro.supersample = kSupersample;
  const povray::RenderResult r = povray::render_animation(
      povray::animation_pov({view}, "markers.inc"), 1, width, height, dir, "m", ro);
  EXPECT_EQ(r.error, "");
  if (!r.error.empty()) return {};
  std::string error;
  cv::Mat image = povray::load_frame(r.files[0], kSupersample, &error);
  EXPECT_FALSE(image.empty()) << error;
  return image;
}

// Intensity centroid of the blob within `half` px of `near` (grey above 10% of the window's peak).
std::optional<Eigen::Vector2d> centroid(const cv::Mat& bgr, const Eigen::Vector2d& near, int half) {
  double sw = 0, su = 0, sv = 0, peak = 0;
  const int u0 = static_cast<int>(std::lround(near.x())),
            v0 = static_cast<int>(std::lround(near.y()));
  for (int pass = 0; pass < 2; ++pass) {
    for (int v = std::max(0, v0 - half); v <= std::min(bgr.rows - 1, v0 + half); ++v) {
      for (int u = std::max(0, u0 - half); u <= std::min(bgr.cols - 1, u0 + half); ++u) {
        const cv::Vec3b px = bgr.at<cv::Vec3b>(v, u);
        const double g = (px[0] + px[1] + px[2]) / 3.0;
        if (pass == 0) {
          peak = std::max(peak, g);
        } else if (g > 0.1 * peak) {
          sw += g;
          su += g * u;
          sv += g * v;
        }
      }
    }
  }
  if (peak < 40 || sw <= 0) return std::nullopt;
  return Eigen::Vector2d(su / sw, sv / sw);
}

bool have_povray() {
  if (povray::find_povray()) return true;
  ADD_FAILURE() << "povray is not installed: run ./vireo setup (Debian package povray); the "
                   "POV-Ray datasets cannot be rendered without it";
  return false;
}

TEST(PovrayGeometry, ParabolicMirrorMatchesTheUnifiedModelWithXiOne) {
  if (!have_povray()) return;
  const fs::path dir = fresh_dir("omni");
  const povray::ParabolicOmni mirror;
  geometry::Pose body_T_sensor = geometry::Pose::Identity();
  body_T_sensor.translation() = Vec3(0, 0, 0.3);  // as the simulator mounts it
  const sensor::CameraInfo info = through_yaml(mirror.camera_info(body_T_sensor, 15));
  const camera::OmniCamera model = info.omni();
  ASSERT_DOUBLE_EQ(model.xi, 1.0);
  const geometry::Pose world_T_cam = body_pose() * info.body_T_sensor;

  // Points all round, from 50 deg below to 18 deg above the camera's equator, 15-40 m away.
  std::vector<Vec3> world;
  std::vector<Eigen::Vector2d> expected;
  for (int k = 0; k < 10; ++k) {
    const double az = geometry::rad(17 + 36 * k);
    const double el = geometry::rad(-50 + 68 * ((k * 7) % 10) / 9.0);  // in the camera frame
    const double range = 15 + 25 * ((k * 3) % 10) / 9.0;
    // Camera frame z is down: a direction at elevation el has z = -sin(el).
    const Vec3 p_cam =
        range * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el));
    const auto px = model.project(p_cam);
    ASSERT_TRUE(px);
    const double r = std::hypot(px->x() - model.cu, px->y() - model.cv);
    ASSERT_GT(r, mirror.inner_radius_px + 6);
    ASSERT_LT(r, mirror.rim_radius_px - 6);
    world.push_back(world_T_cam * p_cam);
    expected.push_back(*px);
  }
  // 0.016 rad: 2-5 px across, whatever the range.
  std::string inc = kBlackWorld;
  for (const Vec3& p : world) inc += marker(p, world_T_cam.translation(), 0.016);
  const cv::Mat image = render_one(dir, inc, mirror.view(world_T_cam), model.width, model.height);
  ASSERT_FALSE(image.empty());
  double worst = 0;
  for (std::size_t k = 0; k < world.size(); ++k) {
    const auto c = centroid(image, expected[k], 9);
    ASSERT_TRUE(c) << "no marker near the model's pixel " << expected[k].transpose();
    const double err_px = (*c - expected[k]).norm();
    worst = std::max(worst, err_px);
    EXPECT_LT(err_px, 1.0) << "marker " << k << ": POV-Ray " << c->transpose() << ", model "
                           << expected[k].transpose();
  }
  std::printf("omni: %zu markers, worst |POV-Ray - model| %.3f px\n", world.size(), worst);
}

TEST(PovrayGeometry, MirrorFillsTheMaskAndTheMountIsBlack) {
  if (!have_povray()) return;
  const fs::path dir = fresh_dir("mask");
  const povray::ParabolicOmni mirror;
  geometry::Pose world_T_cam = geometry::Pose::Identity();
  world_T_cam.translation() = Vec3(0, 0, -10);
  // A white world: every mirror pixel is bright, the mount round it black.
  const std::string inc =
      "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\nbackground { rgb 1 }\n";
  const cv::Mat image = render_one(dir, inc, mirror.view(world_T_cam), mirror.width, mirror.height);
  ASSERT_FALSE(image.empty());
  const cv::Mat mask = mirror.mask();
  int dark_in_mask = 0, usable = 0;
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const cv::Vec3b px = image.at<cv::Vec3b>(v, u);
      const int g = (px[0] + px[1] + px[2]) / 3;
      const double r = std::hypot(u - mirror.cu_px, v - mirror.cv_px);
      if (mask.at<unsigned char>(v, u)) {
        ++usable;
        if (g < 150) ++dark_in_mask;
      } else if (r > mirror.rim_radius_px + 2) {
        ASSERT_LT(g, 5) << "outside the rim at (" << u << ", " << v << ")";
      }
    }
  }
  EXPECT_GT(usable, 100000);
  EXPECT_EQ(dark_in_mask, 0);
}

TEST(PovrayGeometry, PerspectiveCameraMatchesThePinholeModel) {
  if (!have_povray()) return;
  const fs::path dir = fresh_dir("pinhole");
  const povray::PovPinhole lens = povray::PovPinhole::from_hfov(320, 240, geometry::rad(62));
  // POV-Ray's `angle 62` would give the same f: (320 / 2) / tan(31 deg).
  EXPECT_NEAR(lens.fu_px, 160 / std::tan(geometry::rad(31)), 1e-9);
  geometry::Pose body_T_left = geometry::Pose::Identity();
  body_T_left.linear() << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // the simulator's stereo mount
  body_T_left.translation() = Vec3(0.05, -0.05, 0.2);
  const sensor::CameraInfo info = through_yaml(lens.camera_info("cam_left", body_T_left, 15));
  const camera::PinholeCamera model = info.pinhole();
  const geometry::Pose world_T_cam = body_pose() * info.body_T_sensor;
  std::vector<Vec3> world;
  std::vector<Eigen::Vector2d> expected;
  for (int k = 0; k < 9; ++k) {
    const Eigen::Vector2d target(25 + 130 * (k % 3) + 3.3 * k, 20 + 95 * (k / 3) + 1.7 * k);
    const double depth = 4 + k;
    const Vec3 p_cam = depth * model.ray(target) / model.ray(target).z();
    world.push_back(world_T_cam * p_cam);
    expected.push_back(*model.project(p_cam));
  }
  std::string inc = kBlackWorld;
  for (const Vec3& p : world) inc += marker(p, world_T_cam.translation(), 0.008);
  const cv::Mat image =
      render_one(dir, inc, lens.view(world_T_cam, kSupersample), model.width, model.height);
  ASSERT_FALSE(image.empty());
  double worst = 0;
  for (std::size_t k = 0; k < world.size(); ++k) {
    const auto c = centroid(image, expected[k], 7);
    ASSERT_TRUE(c) << "no marker near the model's pixel " << expected[k].transpose();
    const double err_px = (*c - expected[k]).norm();
    worst = std::max(worst, err_px);
    EXPECT_LT(err_px, 1.0) << "marker " << k << ": POV-Ray " << c->transpose() << ", model "
                           << expected[k].transpose();
  }
  std::printf("pinhole: %zu markers, worst |POV-Ray - model| %.3f px\n", world.size(), worst);
}

}  // namespace
