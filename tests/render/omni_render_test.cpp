// The omni renderer's geometry (the true horizon lies on the rendered sky/ground boundary), its
// mask, and determinism.
#include "render/kernel.h"
#include "render/omni_renderer.h"
#include "render/scenes.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace vireo::render {
namespace {

using geometry::kPi;
using geometry::rad;

/// Sky-ness as the paper's segmentation weighs it: 3 B^2 / (R + G + B), bilinear.
double skyness(const cv::Mat& bgr, double u, double v) {
  const int x = static_cast<int>(std::floor(u)), y = static_cast<int>(std::floor(v));
  const double ax = u - x, ay = v - y;
  auto f = [&](int xx, int yy) {
    const cv::Vec3b p = bgr.at<cv::Vec3b>(yy, xx);
    const double s = p[0] + p[1] + p[2];
    return s > 0 ? 3.0 * p[0] * p[0] / s : 0.0;
  };
  return (f(x, y) * (1 - ax) + f(x + 1, y) * ax) * (1 - ay) +
         (f(x, y + 1) * (1 - ax) + f(x + 1, y + 1) * ax) * ay;
}

struct HorizonCheck {
  int points = 0;
  double max_err_px = 0;
  double sum_sq = 0;
};

double distance_to_polyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& line) {
  double best = 1e30;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::Vector2d a = line[i], b = line[i + 1];
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

/// Detects the ground-to-sky transition along radial lines from the image centre and measures
/// its distance to the true horizon (world horizontal directions projected with the model).
void check_horizon(const OmniRenderer& r, const cv::Mat& img, const geometry::Pose& pose,
                   HorizonCheck& out) {
  const camera::OmniCamera& cam = r.camera();
  const OmniRig& rig = r.rig();
  const geometry::Mat3 camera_R_world = pose.linear().transpose();
  std::vector<Eigen::Vector2d> horizon;
  for (int i = 0; i <= 7200; ++i) {
    const double a = 2 * kPi * i / 7200;
    const auto px = cam.project(camera_R_world * geometry::Vec3(std::cos(a), std::sin(a), 0));
    if (px) horizon.push_back(*px);
  }
  out = {};
  const Eigen::Vector2d c(cam.cu, cam.cv);
  for (int k = 0; k < 720; ++k) {
    const double phi = 2 * kPi * k / 720;
    const Eigen::Vector2d dir(std::cos(phi), std::sin(phi));
    // Where the true horizon crosses this line, if it does inside the ring and off the struts.
    double r_true = -1;
    for (double rr = rig.centre_radius_px + 4; rr < rig.rim_radius_px - 4; rr += 0.05) {
      const auto xs = cam.lift(c + rr * dir);
      if (!xs) continue;
      if ((pose.linear() * *xs).z() <= 0) {
        r_true = rr;
        break;
      }
    }
    if (r_true < 0 || r_true < rig.centre_radius_px + 8 || r_true > rig.rim_radius_px - 8) continue;
    const auto xs = cam.lift(c + r_true * dir);
    const double az = std::atan2(xs->y(), xs->x());
    bool near_strut = false;
    for (const double s : rig.strut_azimuths_rad) {
      double d = std::fmod(std::abs(az - s), 2 * kPi);
      d = std::min(d, 2 * kPi - d);
      near_strut |= d < rig.strut_half_width_rad + 0.05;
    }
    if (near_strut) continue;
    // Outwards from the centre: the first place the sky-ness rises past the midpoint between the
    // ground just inside and the sky just outside.
    std::vector<double> prof;
    const double r0 = rig.centre_radius_px + 3, r1 = rig.rim_radius_px - 3, step = 0.125;
    for (double rr = r0; rr < r1; rr += step) {
      const Eigen::Vector2d p = c + rr * dir;
      prof.push_back(skyness(img, p.x(), p.y()));
    }
    int first_sky = -1;
    for (std::size_t i = 0; i < prof.size(); ++i) {
      if (prof[i] > 225) {
        first_sky = static_cast<int>(i);
        break;
      }
    }
    ASSERT_GE(first_sky, 0) << "no sky along phi=" << phi;
    // The ground's haze brightens continuously towards the horizon; the boundary is the step
    // from hazed ground to sky: take the levels 2 px either side of the first sky-like sample.
    const int w = static_cast<int>(2 / step);
    const int i_in = std::max(0, first_sky - w),
              i_out = std::min<int>(prof.size() - 1, first_sky + w);
    const double mid = 0.5 * (prof[i_in] + prof[i_out]);
    double r_det = -1;
    for (int i = i_in; i < i_out; ++i) {
      if (prof[i] <= mid && prof[i + 1] > mid) {
        r_det = r0 + step * (i + (mid - prof[i]) / (prof[i + 1] - prof[i]));
        break;
      }
    }
    ASSERT_GT(r_det, 0);
    const double err = distance_to_polyline(c + r_det * dir, horizon);
    if (std::getenv("VIREO_HORIZON_DEBUG")) {
      std::printf("phi %.3f r_true %.2f r_det %.2f err %.2f in %.0f out %.0f\n", phi, r_true, r_det,
                  err, prof[i_in], prof[i_out]);
    }
    ++out.points;
    out.max_err_px = std::max(out.max_err_px, err);
    out.sum_sq += err * err;
  }
}

TEST(OmniRenderer, TrueHorizonLiesOnTheRenderedBoundary) {
  WorldConfig cfg;
  cfg.cloud_cover = 0;
  cfg.hills_max_elevation_rad = 0;
  const World world(cfg);
  const OmniRenderer r(testing::omni_camera(), world, testing::omni_rig());
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> roll(-rad(30), rad(30)), pitch(-rad(20), rad(20)),
      yaw(-kPi, kPi), xy(-500, 500), height(15, 120);
  double worst = 0, sum_sq = 0;
  int points = 0;
  const int attitudes = 60;
  for (int i = 0; i < attitudes; ++i) {
    const geometry::Pose pose =
        testing::pose({xy(rng), xy(rng), -height(rng)}, {roll(rng), pitch(rng), yaw(rng)});
    RenderState s;
    s.world_T_camera = pose;
    s.noise_seed = static_cast<std::uint64_t>(i);
    const cv::Mat img = r.render(s);
    HorizonCheck h;
    check_horizon(r, img, pose, h);
    EXPECT_GT(h.points, 150) << "attitude " << i;
    EXPECT_LE(h.max_err_px, 1.5) << "attitude " << i;
    worst = std::max(worst, h.max_err_px);
    sum_sq += h.sum_sq;
    points += h.points;
  }
  std::printf("horizon: %d attitudes, %d boundary points, max %.3f px, rms %.3f px\n", attitudes,
              points, worst, std::sqrt(sum_sq / points));
  EXPECT_LE(worst, 1.5);
}

TEST(OmniRenderer, MaskExcludesRimCentreAndStruts) {
  const World world;
  const OmniRig rig = testing::omni_rig();
  const OmniRenderer r(testing::omni_camera(), world, rig);
  const cv::Mat& mask = r.mask();
  ASSERT_EQ(mask.type(), CV_8UC1);
  ASSERT_EQ(mask.cols, 640);
  ASSERT_EQ(mask.rows, 480);
  const camera::OmniCamera& cam = r.camera();
  RenderState s;
  s.world_T_camera = testing::pose({0, 0, -30}, {0.1, -0.05, 0.3});
  const cv::Mat img = r.render(s);
  int seen = 0, ring = 0;
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      const double d = std::hypot(u - cam.cu, v - cam.cv);
      const std::uint8_t m = mask.at<std::uint8_t>(v, u);
      ASSERT_TRUE(m == 0 || m == 255);
      if (d > rig.rim_radius_px || d < rig.centre_radius_px) {
        ASSERT_EQ(m, 0) << u << "," << v;
        ASSERT_EQ(img.at<cv::Vec3b>(v, u), cv::Vec3b(0, 0, 0)) << "rim/centre must be black";
        continue;
      }
      ++ring;
      const auto xs = cam.lift({static_cast<double>(u), static_cast<double>(v)});
      const double az = std::atan2(xs->y(), xs->x());
      double strut = 1e9;
      for (const double a : rig.strut_azimuths_rad) {
        double dd = std::fmod(std::abs(az - a), 2 * kPi);
        strut = std::min(strut, std::min(dd, 2 * kPi - dd));
      }
      if (strut <= rig.strut_half_width_rad) {
        ASSERT_EQ(m, 0) << "strut at " << u << "," << v;
        const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
        EXPECT_LT(p[0] + p[1] + p[2], 3 * 90) << "struts are dark";
      } else {
        ASSERT_EQ(m, 255) << u << "," << v;
        ++seen;
      }
    }
  }
  // Four struts of 2 x 0.035 rad cover 4.5% of the ring.
  EXPECT_NEAR(static_cast<double>(seen) / ring, 1 - 4 * 2 * 0.035 / (2 * kPi), 0.01);
}

TEST(OmniRenderer, GroundInsideTheHorizonSkyOutside) {
  const World world;
  const OmniRenderer r(testing::omni_camera(), world, testing::omni_rig());
  RenderState s;
  s.world_T_camera = testing::pose({0, 0, -40}, {0, 0, 0});
  s.noise_sigma = 0;
  const cv::Mat img = r.render(s);
  // Along a line between two struts: well inside the horizon circle (r ~ 159 px) ground, well
  // outside sky.
  const camera::OmniCamera& cam = r.camera();
  double ground = 0, sky = 0;
  for (int k = 0; k < 36; ++k) {
    const double phi = 2 * kPi * k / 36 + 0.05;
    ground += skyness(img, cam.cu + 110 * std::cos(phi), cam.cv + 110 * std::sin(phi));
    sky += skyness(img, cam.cu + 215 * std::cos(phi), cam.cv + 215 * std::sin(phi));
  }
  EXPECT_GT(sky / 36, 2 * ground / 36);
}

TEST(OmniRenderer, Deterministic) {
  RenderState s;
  s.world_T_camera = testing::pose({10, 20, -35}, {0.2, 0.1, 1.0});
  s.noise_seed = 99;
  cv::Mat x, y, z;
  {
    const World a(WorldConfig{});
    const OmniRenderer ra(testing::omni_camera(), a, testing::omni_rig());
    x = ra.render(s);
    y = ra.render(s);
    s.noise_seed = 100;
    EXPECT_GT(cv::norm(x, ra.render(s), cv::NORM_L1), 0) << "noise follows the seed";
    s.noise_seed = 99;
  }
  // The world is rebuilt from scratch (the first one is gone).
  const World b(WorldConfig{});
  const OmniRenderer rb(testing::omni_camera(), b, testing::omni_rig());
  z = rb.render(s);
  EXPECT_EQ(cv::norm(x, y, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(x, z, cv::NORM_INF), 0) << "same seed, rebuilt world";
}

TEST(OmniRenderer, EveryKernelGivesTheSameBytes) {
  const World world;
  const OmniRenderer r(testing::omni_camera(), world, testing::omni_rig());
  RenderState s;
  s.world_T_camera = testing::pose({-300, 150, -60}, {0.3, -0.2, 2.0});
  s.noise_seed = 5;
  set_kernel(Kernel::portable);
  const cv::Mat ref = r.render(s);
  for (const Kernel k : {Kernel::avx2, Kernel::avx512, Kernel::automatic}) {
    set_kernel(k);
    EXPECT_EQ(cv::norm(ref, r.render(s), cv::NORM_INF), 0) << static_cast<int>(active_kernel());
  }
  set_kernel(Kernel::automatic);
}

}  // namespace
}  // namespace vireo::render
