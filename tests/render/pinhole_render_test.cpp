// The pinhole renderer's geometry (a known ground point appears where the model puts it) and
// determinism.
#include "render/kernel.h"
#include "render/pinhole_renderer.h"
#include "render/scenes.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>

namespace vireo::render {
namespace {

using geometry::rad;
using geometry::Vec3;

/// Centroid of the mark's white cross, weighted by cross coverage, searched inside the pad
/// (a 1.1 m square around the 1 m cross, inside the 1.2 m pad, so no ground is included).
std::optional<Eigen::Vector2d> cross_centroid(const cv::Mat& img, const camera::PinholeCamera& cam,
                                              const geometry::Pose& world_T_camera,
                                              const Target& mark) {
  const geometry::Mat3 R = Eigen::AngleAxisd(mark.yaw_rad, Vec3::UnitZ()).toRotationMatrix();
  std::vector<cv::Point> poly;
  const double h = 0.55;
  const Eigen::Vector2d corners[4] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (int k = 0; k < 4; ++k) {
    for (int j = 0; j < 20; ++j) {  // sampled edges: distortion bends them
      const Eigen::Vector2d q = corners[k] + (corners[(k + 1) % 4] - corners[k]) * (j / 20.0);
      const auto px =
          cam.project(world_T_camera.inverse() * (mark.world_p_m + R * Vec3(q.x(), q.y(), 0)));
      if (!px) return std::nullopt;
      poly.emplace_back(static_cast<int>(std::lround(px->x())),
                        static_cast<int>(std::lround(px->y())));
    }
  }
  cv::Mat region = cv::Mat::zeros(img.size(), CV_8UC1);
  cv::fillPoly(region, std::vector<std::vector<cv::Point>>{poly}, 255);
  cv::erode(region, region, cv::Mat());  // stay clear of the pad's edge
  double lo = 1e9, hi = 0;
  for (int v = 0; v < img.rows; ++v) {
    for (int u = 0; u < img.cols; ++u) {
      if (!region.at<std::uint8_t>(v, u)) continue;
      const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
      lo = std::min<double>(lo, p[0] + p[1] + p[2]);
      hi = std::max<double>(hi, p[0] + p[1] + p[2]);
    }
  }
  if (hi - lo < 150) return std::nullopt;
  double su = 0, sv = 0, n = 0;
  for (int v = 0; v < img.rows; ++v) {
    for (int u = 0; u < img.cols; ++u) {
      if (!region.at<std::uint8_t>(v, u)) continue;
      const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
      const double w = std::clamp((p[0] + p[1] + p[2] - lo) / (hi - lo) * 1.25 - 0.125, 0.0, 1.0);
      su += w * u;
      sv += w * v;
      n += w;
    }
  }
  if (n < 10) return std::nullopt;
  return Eigen::Vector2d(su / n, sv / n);
}

struct Case {
  geometry::Pose world_T_camera;
  Vec3 mark;
};

double check_cases(const PinholeRenderer& r, const std::vector<Case>& cases, const char* name) {
  double worst = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    RenderState s;
    s.world_T_camera = cases[i].world_T_camera;
    s.noise_seed = i;
    s.targets.push_back({Target::Kind::ground_mark, cases[i].mark, 0.4 * i});
    const cv::Mat with = r.render(s);
    const auto expected = r.camera().project(s.world_T_camera.inverse() * cases[i].mark);
    const auto found = cross_centroid(with, r.camera(), s.world_T_camera, s.targets.back());
    EXPECT_TRUE(expected && found) << name << " case " << i;
    if (!expected || !found) continue;
    const double err = (*found - *expected).norm();
    if (const char* dir = std::getenv("VIREO_RENDER_DEBUG"); dir && err > 1.0) {
      cv::imwrite(std::string(dir) + "/" + name + std::to_string(i) + ".png", with);
    }
    EXPECT_LT(err, 1.0) << name << " case " << i << ": expected " << expected->transpose()
                        << " found " << found->transpose();
    worst = std::max(worst, err);
  }
  std::printf("%s: %zu cases, max |centroid - project| = %.3f px\n", name, cases.size(), worst);
  return worst;
}

TEST(PinholeRenderer, KnownGroundPointAppearsWhereTheModelProjectsIt) {
  const World world;
  const PinholeRenderer stereo(testing::stereo_camera(), world);
  const PinholeRenderer track(testing::tracking_camera(), world);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> tilt(-rad(8), rad(8)), yaw(-3.14, 3.14), xy(-200, 200),
      h(4, 9), off(-1.0, 1.0);
  for (const double side : {-0.05, 0.05}) {  // left and right camera of the pair
    std::vector<Case> cases;
    for (int i = 0; i < 12; ++i) {
      const Vec3 p(xy(rng), xy(rng), -h(rng));
      const geometry::EulerZyx e{tilt(rng), tilt(rng), yaw(rng)};
      const geometry::Pose cam = testing::pose(p, e, testing::body_R_down_camera(), {0, side, 0.1});
      // A point on the ground near the optical axis, a little off-centre.
      const Vec3 axis = cam.linear() * Vec3::UnitZ();
      const Vec3 g = cam.translation() + axis * (-cam.translation().z() / axis.z());
      cases.push_back({cam, Vec3(g.x() + off(rng), g.y() + off(rng), 0)});
    }
    check_cases(stereo, cases, side < 0 ? "stereo left" : "stereo right");
  }
  std::vector<Case> cases;
  for (int i = 0; i < 12; ++i) {
    const Vec3 p(xy(rng), xy(rng), -(15 + 2 * h(rng)));
    const geometry::EulerZyx e{tilt(rng), tilt(rng), yaw(rng)};
    const geometry::Pose cam =
        testing::pose(p, e, testing::body_R_forward_camera(rad(50) + tilt(rng)));
    const Vec3 axis = cam.linear() * Vec3::UnitZ();
    const Vec3 g = cam.translation() + axis * (-cam.translation().z() / axis.z());
    cases.push_back({cam, Vec3(g.x() + 3 * off(rng), g.y() + 3 * off(rng), 0)});
  }
  check_cases(track, cases, "tracking");
}

TEST(PinholeRenderer, DistortedCameraAlsoMatchesTheModel) {
  const World world;
  camera::PinholeCamera cam = testing::tracking_camera();
  cam.k1 = -0.18;
  cam.k2 = 0.04;
  cam.p1 = 0.001;
  const PinholeRenderer track(cam, world);
  std::vector<Case> cases;
  for (int i = 0; i < 6; ++i) {
    const geometry::Pose pose =
        testing::pose({10.0 * i, 0, -20}, {0, 0, 0.5 * i}, testing::body_R_down_camera());
    const Vec3 axis = pose.linear() * Vec3::UnitZ();
    const Vec3 g = pose.translation() + axis * 20.0;
    // Towards the image corner, where the distortion is strong.
    cases.push_back({pose, g + pose.linear() * Vec3(3.0 + 0.8 * i, 2.5, 0)});
  }
  check_cases(track, cases, "tracking (distorted)");
}

TEST(PinholeRenderer, VanIsDrawnWithItsShadow) {
  const World world;
  const PinholeRenderer track(testing::tracking_camera(), world);
  RenderState s;
  s.world_T_camera = testing::pose({0, 0, -30}, {0, 0, 0}, testing::body_R_down_camera());
  s.noise_sigma = 0;
  const cv::Mat without = track.render(s);
  s.targets.push_back({Target::Kind::van, Vec3(0, 0, 0), 0.3});
  const cv::Mat with = track.render(s);
  cv::Mat diff;
  cv::absdiff(with, without, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  const int changed = cv::countNonZero(diff > 20);
  // Roof 5 x 2 m at 30 m with f = 700: ~ 117 x 47 px, plus sides and shadow.
  EXPECT_GT(changed, 4000);
  EXPECT_LT(changed, 20000);
  // The roof's centre is bright (white van).
  const cv::Vec3b c = with.at<cv::Vec3b>(240, 320);
  EXPECT_GT(c[0] + c[1] + c[2], 3 * 150);
}

TEST(PinholeRenderer, DeterministicAndIdenticalAcrossKernels) {
  const World world;
  const PinholeRenderer r(testing::stereo_camera(), world);
  RenderState s;
  s.world_T_camera = testing::pose({3, 4, -2}, {0.05, -0.03, 0.7}, testing::body_R_down_camera());
  s.noise_seed = 17;
  s.targets.push_back({Target::Kind::van, Vec3(5, 4, 0), 0.2});
  const cv::Mat a = r.render(s), b = r.render(s);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  for (const Kernel k : {Kernel::portable, Kernel::avx2, Kernel::avx512}) {
    set_kernel(k);
    EXPECT_EQ(cv::norm(a, r.render(s), cv::NORM_INF), 0) << static_cast<int>(k);
  }
  set_kernel(Kernel::automatic);
  cv::Mat reused(10, 10, CV_8UC1);
  r.render(s, reused);
  EXPECT_EQ(reused.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(a, reused, cv::NORM_INF), 0);
}

TEST(PinholeRenderer, SensorEffects) {
  const World world;
  const PinholeRenderer r(testing::stereo_camera(), world);
  RenderState s;
  s.world_T_camera = testing::pose({0, 0, -5}, {0, 0, 0}, testing::body_R_down_camera());
  s.noise_sigma = 0;
  s.blur_sigma_px = 0;
  const cv::Mat clean = r.render(s);
  s.noise_sigma = 3;
  cv::Mat noisy = r.render(s);
  cv::Mat d;
  cv::subtract(noisy, clean, d, cv::noArray(), CV_32F);
  cv::Scalar mean, sd;
  cv::meanStdDev(d.reshape(1), mean, sd);
  EXPECT_NEAR(sd[0], 3.0, 0.3);
  EXPECT_NEAR(mean[0], 0.0, 0.2);
  s.noise_sigma = 0;
  s.exposure = 0.5;
  const cv::Mat dark = r.render(s);
  EXPECT_NEAR(cv::mean(dark)[1], 0.5 * cv::mean(clean)[1], 1.0);
  s.exposure = 1;
  s.blur_sigma_px = 1.0;
  const cv::Mat blurred = r.render(s);
  cv::Mat lap_a, lap_b;
  cv::Laplacian(clean, lap_a, CV_32F);
  cv::Laplacian(blurred, lap_b, CV_32F);
  EXPECT_LT(cv::norm(lap_b), 0.7 * cv::norm(lap_a)) << "blur removes fine detail";
}

}  // namespace
}  // namespace vireo::render
