// The ground plane from exact synthetic stereo matches: disparity plane <-> metric plane, the
// robust fit with outliers, tilted ground, too few points.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stereo/plane.h"

namespace vireo::stereo {
namespace {

camera::PinholeCamera cam() {
  camera::PinholeCamera c;
  c.width = 320;
  c.height = 240;
  c.fu = c.fv = 277.128;
  c.cu = 159.5;
  c.cv = 119.5;
  return c;
}

/// Exact (u, v, d) of points of the plane n.X = h seen by the rig (baseline b).
std::vector<Eigen::Vector3d> plane_points(const Eigen::Vector3d& n, double h, double b, int count,
                                          unsigned seed) {
  const auto c = cam();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(10, 310), v(10, 230);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d m((u(rng) - c.cu) / c.fu, (v(rng) - c.cv) / c.fv, 1);
    const double z = h / n.dot(m);
    out.emplace_back(m.x() * c.fu + c.cu, m.y() * c.fv + c.cv, c.fu * b / z);
  }
  return out;
}

TEST(Plane, MetricAndDisparityPlanesAreInverse) {
  MetricPlane m;
  m.normal = Eigen::Vector3d(0.2, -0.1, 1).normalized();
  m.distance_m = 4.2;
  const MetricPlane back = metric_plane(disparity_plane(m, cam(), 0.1), cam(), 0.1);
  EXPECT_NEAR(back.distance_m, 4.2, 1e-12);
  EXPECT_NEAR((back.normal - m.normal).norm(), 0, 1e-12);
}

TEST(Plane, HeightFromExactMatchesWhateverTheTilt) {
  for (double tilt_deg : {0.0, 10.0, 25.0}) {
    const double t = tilt_deg * M_PI / 180;
    const Eigen::Vector3d n(std::sin(t) * 0.6, std::sin(t) * 0.8, std::cos(t));
    const auto pts = plane_points(n, 3.7, 0.1, 120, 1);
    std::vector<unsigned char> in;
    const PlaneFit f = fit_plane(pts, cam(), 0.1, PlaneConfig{}, in);
    ASSERT_TRUE(f.valid) << f.reason;
    EXPECT_EQ(f.inliers, 120);
    EXPECT_NEAR(f.metric.distance_m, 3.7, 1e-9) << tilt_deg;
    EXPECT_NEAR((f.metric.normal - n).norm(), 0, 1e-9) << tilt_deg;
    EXPECT_LT(f.residual_px, 1e-9);
  }
}

TEST(Plane, ToleratesBadMatchesAndNoise) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.05, -0.08, 1).normalized();
  auto pts = plane_points(n, 6.0, 0.1, 150, 2);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.1);
  std::uniform_real_distribution<double> wild(1, 40);
  std::vector<unsigned char> truth(pts.size(), 1);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i % 3 == 0) {
      pts[i].z() = wild(rng);  // a third of the matches are wrong
      truth[i] = std::abs(pts[i].z() - plane_points(n, 6.0, 0.1, 150, 2)[i].z()) < 0.4;
    } else {
      pts[i].z() += noise(rng);
    }
  }
  std::vector<unsigned char> in;
  const PlaneFit f = fit_plane(pts, cam(), 0.1, PlaneConfig{}, in);
  ASSERT_TRUE(f.valid) << f.reason;
  // sigma_d = 0.1 px at d = 4.6 px: per point sigma_Z = 0.13 m; 100 inliers average it.
  EXPECT_NEAR(f.metric.distance_m, 6.0, 0.05);
  // Normal: the LS disparity gradient has sigma ~ sigma_d / (sqrt(N) std(u)) ~ 1.2e-4 px/px,
  // i.e. ~0.012 rad of tilt at this height: allow 3 sigma.
  EXPECT_LT(std::acos(f.metric.normal.dot(n)), 0.04);
  int wrong_in = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) wrong_in += in[i] && !truth[i];
  EXPECT_EQ(wrong_in, 0);
  EXPECT_NEAR(f.residual_px, 0.1, 0.03);
}

TEST(Plane, TooFewOrScatteredPointsAreInvalidWithAReason) {
  std::vector<unsigned char> in;
  const auto few = plane_points(Eigen::Vector3d::UnitZ(), 2, 0.1, 5, 4);
  PlaneFit f = fit_plane(few, cam(), 0.1, PlaneConfig{}, in);
  EXPECT_FALSE(f.valid);
  EXPECT_EQ(f.reason, "plane: 5 stereo points, need 15");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(1, 40);
  auto noise = plane_points(Eigen::Vector3d::UnitZ(), 2, 0.1, 60, 6);
  for (auto& p : noise) p.z() = d(rng);  // random disparities: no plane
  f = fit_plane(noise, cam(), 0.1, PlaneConfig{}, in);
  EXPECT_FALSE(f.valid);
  EXPECT_NE(f.reason.find("inliers"), std::string::npos) << f.reason;
}

}  // namespace
}  // namespace vireo::stereo
