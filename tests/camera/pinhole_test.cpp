// The pinhole model against cv::projectPoints, and ray = inverse of project.
#include "camera/pinhole.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <random>
#include <vector>

namespace vireo::camera {
namespace {

PinholeCamera camera(bool distorted) {
  PinholeCamera c{640, 480, 700.0, 702.0, 321.0, 238.5};
  if (distorted) {
    c.k1 = -0.21;
    c.k2 = 0.06;
    c.p1 = 0.0012;
    c.p2 = -0.0008;
  }
  return c;
}

TEST(PinholeCamera, ProjectMatchesCvProjectPoints) {
  for (const bool distorted : {false, true}) {
    const PinholeCamera c = camera(distorted);
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> xy(-0.5, 0.5), z(0.5, 50);
    std::vector<cv::Point3d> obj;
    for (int i = 0; i < 5000; ++i) {
      const double zz = z(rng);
      obj.emplace_back(xy(rng) * zz, xy(rng) * zz * 0.75, zz);
    }
    std::vector<cv::Point2d> img;
    const cv::Matx33d K(c.fu, 0, c.cu, 0, c.fv, c.cv, 0, 0, 1);
    cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K,
                      cv::Vec4d(c.k1, c.k2, c.p1, c.p2), img);
    double worst = 0;
    for (std::size_t i = 0; i < obj.size(); ++i) {
      const auto px = c.project({obj[i].x, obj[i].y, obj[i].z});
      ASSERT_TRUE(px);
      worst = std::max(worst, (*px - Eigen::Vector2d(img[i].x, img[i].y)).norm());
    }
    EXPECT_LT(worst, 1e-9) << "distorted=" << distorted;
  }
}

TEST(PinholeCamera, RayInvertsProject) {
  for (const bool distorted : {false, true}) {
    const PinholeCamera c = camera(distorted);
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(0, 639), v(0, 479);
    double worst_px = 0;
    for (int i = 0; i < 5000; ++i) {
      const Eigen::Vector2d px(u(rng), v(rng));
      const Eigen::Vector3d r = c.ray(px);
      EXPECT_NEAR(r.norm(), 1.0, 1e-12);
      EXPECT_GT(r.z(), 0);
      worst_px = std::max(worst_px, (*c.project(r * 7.0) - px).norm());
    }
    EXPECT_LT(worst_px, 1e-9) << "distorted=" << distorted;
  }
}

TEST(PinholeCamera, BehindTheCameraIsNotProjected) {
  const PinholeCamera c = camera(false);
  EXPECT_FALSE(c.project({0, 0, -1}));
  EXPECT_FALSE(c.project({1, 1, 0}));
  EXPECT_TRUE(c.contains(*c.project({0, 0, 1})));
  EXPECT_FALSE(c.contains(*c.project({10, 0, 1})));
}

TEST(Distortion, UndistortInvertsDistort) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> m(-0.6, 0.6);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d p(m(rng), m(rng));
    const Eigen::Vector2d d = distort(p, -0.2, 0.05, 0.001, -0.002);
    const auto back = undistort(d, -0.2, 0.05, 0.001, -0.002);
    ASSERT_TRUE(back);
    EXPECT_LT((*back - p).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace vireo::camera
