// The world's radiometry: sky and ground separable the way the paper's segmentation expects, with
// clouds, sun and hills as realistic outliers; determinism per seed.
#include "render/world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace vireo::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

double skyness(const Eigen::Vector3f& rgb) {
  const double r = std::min(255.0f, rgb.x()), g = std::min(255.0f, rgb.y()),
               b = std::min(255.0f, rgb.z());
  return 3 * b * b / std::max(r + g + b, 1.0);
}

Eigen::Vector3d dir(double az, double el) {
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el)};
}

std::vector<double> sample(const World& w, double el_lo, double el_hi, int n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> az(-kPi, kPi), el(el_lo, el_hi), xy(-2000, 2000);
  std::vector<double> out;
  for (int i = 0; i < n; ++i) {
    out.push_back(skyness(w.radiance({xy(rng), xy(rng), -40}, dir(az(rng), el(rng)))));
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(World, SkyAndGroundAreSeparableBySkyness) {
  const World w(WorldConfig{});
  const std::vector<double> sky = sample(w, 0.02, 1.5, 4000);
  const std::vector<double> ground = sample(w, -1.5, -0.02, 4000);
  const double sky_median = sky[sky.size() / 2], ground_median = ground[ground.size() / 2];
  const double ground_p95 = ground[ground.size() * 95 / 100], sky_p5 = sky[sky.size() * 5 / 100];
  std::printf("3B^2/(R+G+B): sky median %.0f (p5 %.0f), ground median %.0f (p95 %.0f)\n",
              sky_median, sky_p5, ground_median, ground_p95);
  EXPECT_GT(sky_median, 2.0 * ground_median);
  EXPECT_GT(sky_p5, ground_median);
}

TEST(World, CloudsAndSunMakeOutliers) {
  WorldConfig clear;
  clear.cloud_cover = 0;
  WorldConfig cloudy;
  cloudy.cloud_cover = 0.6;
  const std::vector<double> a = sample(World(clear), 0.05, 1.5, 3000);
  const std::vector<double> b = sample(World(cloudy), 0.05, 1.5, 3000);
  const double thr = 0.8 * a[a.size() / 2];
  const auto below = [&](const std::vector<double>& v) {
    return static_cast<double>(std::lower_bound(v.begin(), v.end(), thr) - v.begin()) / v.size();
  };
  std::printf("sky samples below 0.8 x clear median: clear %.3f, 60%% cloud %.3f\n", below(a),
              below(b));
  EXPECT_LT(below(a), 0.02);
  EXPECT_GT(below(b), 0.10);
  // The sun saturates at exposure 1 and is white-ish.
  const World w(WorldConfig{});
  const Eigen::Vector3f sun = w.radiance({0, 0, -40}, w.sun_direction());
  EXPECT_GT(sun.minCoeff(), 255);
}

TEST(World, HillsRiseAboveTheHorizonWithinTheirLimit) {
  WorldConfig cfg;
  cfg.hills_max_elevation_rad = 0.05;
  const World w(cfg);
  double hi = 0, lo = 1;
  for (double az = -kPi; az < kPi; az += 0.001) {
    const double e = w.skyline_elevation_rad(az);
    hi = std::max(hi, e);
    lo = std::min(lo, e);
  }
  EXPECT_LE(hi, 0.05 + 1e-12);
  EXPECT_GE(lo, 0.0);
  EXPECT_GT(hi, 0.03);
  // Just below the silhouette it is not sky-coloured.
  int darker = 0;
  for (double az = -kPi; az < kPi; az += 0.05) {
    const double e = w.skyline_elevation_rad(az);
    if (e < 0.01) continue;
    const double below = skyness(w.radiance({0, 0, -40}, dir(az, 0.5 * e)));
    const double above = skyness(w.radiance({0, 0, -40}, dir(az, e + 0.02)));
    darker += below < 0.8 * above;
  }
  EXPECT_GT(darker, 20);
}

TEST(World, SunDirectionFollowsTheConfiguration) {
  WorldConfig cfg;
  cfg.sun_elevation_rad = 0.5;
  cfg.sun_azimuth_rad = 1.0;
  const Eigen::Vector3d s = World(cfg).sun_direction();
  EXPECT_NEAR(std::asin(-s.z()), 0.5, 1e-6);
  EXPECT_NEAR(std::atan2(s.y(), s.x()), 1.0, 1e-6);
}

TEST(World, DeterministicPerSeed) {
  WorldConfig a;
  a.seed = 7;
  WorldConfig b = a;
  b.seed = 8;
  const World w1(a), w2(a), w3(b);
  int differ = 0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-500, 500), el(-1.2, -0.1), az(-kPi, kPi);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(xy(rng), xy(rng), -10);
    const Eigen::Vector3d d = dir(az(rng), el(rng));
    EXPECT_EQ(w1.radiance(p, d), w2.radiance(p, d));
    differ += (w1.radiance(p, d) - w3.radiance(p, d)).norm() > 1;
  }
  EXPECT_GT(differ, 150);
}

}  // namespace
}  // namespace vireo::render
