// The horizon plane and roll/pitch from it, on exact synthetic inputs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>

#include "attitude/horizon_fit.h"
#include "camera/omni.h"

namespace vireo::attitude {
namespace {

using geometry::rad;

// Body "down" in the body frame for a ZYX attitude: body_R_world * e_z.
Eigen::Vector3d down_of(double roll, double pitch) {
  return geometry::rotation_from_euler({roll, pitch, 0.7}).transpose() * Eigen::Vector3d::UnitZ();
}

// Points of the horizon (elevation `elev_rad` above it) seen from a body at roll/pitch, in the
// body = camera frame, around `arc_deg` of the circle.
std::vector<Eigen::Vector3d> horizon(double roll, double pitch, double elev_rad, int n,
                                     double arc_deg = 360) {
  const geometry::Mat3 body_R_world = geometry::rotation_from_euler({roll, pitch, 0.7}).transpose();
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double a = rad(arc_deg) * i / n;
    const Eigen::Vector3d w(std::cos(elev_rad) * std::cos(a), std::cos(elev_rad) * std::sin(a),
                            -std::sin(elev_rad));
    pts.push_back(body_R_world * w);
  }
  return pts;
}

TEST(RollPitchFromDown, InvertsZyxEulerAngles) {
  for (double roll : {-0.6, -0.1, 0.0, 0.3, 0.8}) {
    for (double pitch : {-0.5, 0.0, 0.2, 0.45}) {
      const auto e = roll_pitch_from_down(down_of(roll, pitch));
      EXPECT_NEAR(e.roll_rad, roll, 1e-12);
      EXPECT_NEAR(e.pitch_rad, pitch, 1e-12);
    }
  }
  // Signs in words: nose up = positive pitch puts "down" behind (n_x < 0); right wing down =
  // positive roll puts "down" to the left... of the body y axis: n_y > 0.
  EXPECT_LT(down_of(0, rad(10)).x(), 0);
  EXPECT_GT(down_of(rad(10), 0).y(), 0);
}

TEST(FitHorizonPlane, GreatCircleOfKnownTiltGivesItsNormalExactly) {
  const double roll = rad(17), pitch = rad(-9);
  const PlaneFit f = fit_horizon_plane(horizon(roll, pitch, 0, 300));
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_EQ(f.inliers, 300);
  EXPECT_NEAR((f.normal - down_of(roll, pitch)).norm(), 0, 1e-9);
  EXPECT_NEAR(f.offset, 0, 1e-9);
  EXPECT_LT(f.rms_rad, 1e-9);
  const auto e = roll_pitch_from_down(f.normal);
  EXPECT_NEAR(e.roll_rad, roll, 1e-9);
  EXPECT_NEAR(e.pitch_rad, pitch, 1e-9);
}

TEST(FitHorizonPlane, RaisedSkylineIsAbsorbedByTheOffset) {
  // A skyline 1.5 deg above the horizon all round (hills): a small circle, same normal.
  const PlaneFit f = fit_horizon_plane(horizon(rad(5), rad(12), rad(1.5), 200));
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR((f.normal - down_of(rad(5), rad(12))).norm(), 0, 1e-9);
  EXPECT_NEAR(f.offset, -std::sin(rad(1.5)), 1e-9);
  PlaneFitConfig through_centre;
  through_centre.with_offset = false;
  through_centre.reject_floor_rad = 0.05;  // keep every point: only the offset differs
  const PlaneFit g = fit_horizon_plane(horizon(rad(5), rad(12), rad(1.5), 200), through_centre);
  ASSERT_TRUE(g.ok);
  EXPECT_NEAR(g.offset, 0, 1e-15);
}

TEST(FitHorizonPlane, RejectsOutliersAndSurvivesAPartialArc) {
  const double roll = rad(-28), pitch = rad(6);
  auto pts = horizon(roll, pitch, 0, 240, 230);  // strong roll: part of the skyline off-mirror
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.001);
  for (auto& p : pts) p = (p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng))).normalized();
  // 25% outliers: clouds and struts well off the horizon.
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 80; ++i)
    pts.push_back((down_of(roll, pitch) * (0.1 + 0.3 * std::abs(u(rng))) +
                   Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
                      .normalized());
  const PlaneFit f = fit_horizon_plane(pts);
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_GE(f.inliers, 230);
  EXPECT_LE(f.inliers, 250);
  const auto e = roll_pitch_from_down(f.normal);
  EXPECT_NEAR(e.roll_rad, roll, rad(0.1));
  EXPECT_NEAR(e.pitch_rad, pitch, rad(0.1));
  EXPECT_NEAR(f.rms_rad, 0.001, 0.0003);  // the added noise along the normal
}

TEST(FitHorizonPlane, ThroughTheOmniModelTheTiltedCircleComesBackExactly) {
  // Project the tilted horizon with the model, lift the pixels back: the same plane to 1e-9.
  const camera::OmniCamera cam = camera::paper_omni_camera();
  const double roll = rad(11), pitch = rad(-14);
  std::vector<Eigen::Vector3d> lifted;
  for (const auto& p : horizon(roll, pitch, 0, 180)) {
    const auto px = cam.project(p);
    ASSERT_TRUE(px);
    const auto s = cam.lift(*px);
    ASSERT_TRUE(s);
    lifted.push_back(*s);
  }
  const PlaneFit f = fit_horizon_plane(lifted);
  ASSERT_TRUE(f.ok);
  const auto e = roll_pitch_from_down(f.normal);
  EXPECT_NEAR(e.roll_rad, roll, 1e-9);
  EXPECT_NEAR(e.pitch_rad, pitch, 1e-9);
}

TEST(FitHorizonPlane, DegenerateInputsSayWhy) {
  EXPECT_FALSE(fit_horizon_plane({}).ok);
  EXPECT_FALSE(fit_horizon_plane({Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()}).ok);
  // Every point on one spot.
  const PlaneFit f = fit_horizon_plane(std::vector<Eigen::Vector3d>(50, Eigen::Vector3d::UnitX()));
  EXPECT_FALSE(f.ok);
  EXPECT_FALSE(f.reason.empty());
}

}  // namespace
}  // namespace vireo::attitude
