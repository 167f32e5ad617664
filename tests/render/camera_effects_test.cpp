// The camera effects of render/camera_effects.h and RenderState, each measured against its model:
// motion-blurred edge width, shot + read noise deviation, vignetting falloff, JPEG-like PSNR
// (and against OpenCV's codec), and the defaults leaving the frame unchanged.
#include "render/camera_effects.h"
#include "render/pinhole_renderer.h"
#include "render/scenes.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

namespace vireo::render {
namespace {

using geometry::Vec3;

const World& world() {
  static const World w;
  return w;
}

/// The stereo camera looking straight down from h metres, shifted `east_m` (image +u).
geometry::Pose down_pose(double h, double east_m) {
  return testing::pose({0, east_m, -h}, {0, 0, 0}, testing::body_R_down_camera());
}

/// Mean grey (B+G+R)/3 across u in [u0, u1) of the rows v0..v1 of the image.
std::vector<double> row_profile(const cv::Mat& img, int u0, int u1, int v0, int v1) {
  std::vector<double> p;
  for (int u = u0; u < u1; ++u) {
    double s = 0;
    for (int v = v0; v < v1; ++v) {
      const cv::Vec3b px = img.at<cv::Vec3b>(v, u);
      s += (px[0] + px[1] + px[2]) / 3.0;
    }
    p.push_back(s / (v1 - v0));
  }
  return p;
}

/// The 10-90 % rise width (in samples x `step`) of a rising edge profile between the means of
/// its first and last `plateau` samples.
double rise_width(const std::vector<double>& p, int plateau, double step = 1) {
  double lo = 0, hi = 0;
  for (int i = 0; i < plateau; ++i) {
    lo += p[static_cast<std::size_t>(i)] / plateau;
    hi += p[p.size() - 1 - static_cast<std::size_t>(i)] / plateau;
  }
  const auto crossing = [&](double level) {
    const double y = lo + level * (hi - lo);
    for (std::size_t i = 1; i < p.size(); ++i) {
      if (p[i - 1] < y && p[i] >= y) return (i - 1 + (y - p[i - 1]) / (p[i] - p[i - 1])) * step;
    }
    return -1.0;
  };
  return crossing(0.9) - crossing(0.1);
}

/// What a camera moving by `length` px during the exposure records of an ideal step at `edge`
/// (from `lo` to `hi`): each pixel samples the step as the target renderer does inside a
/// target (the mean of its corners: taps at -0.5 and +0.5 px), averaged over the motion's box.
std::vector<double> ideal_blurred_step(std::size_t n, double edge, double lo, double hi,
                                       double length) {
  std::vector<double> p(n);
  const int steps = 2000;
  for (std::size_t j = 0; j < n; ++j) {
    double cover = 0;
    for (int k = 0; k < steps; ++k) {
      const double x = static_cast<double>(j) + ((k + 0.5) / steps - 0.5) * length;
      cover += (0.5 * (x - 0.5 > edge) + 0.5 * (x + 0.5 > edge)) / steps;
    }
    p[j] = lo + (hi - lo) * cover;
  }
  return p;
}

TEST(CameraEffects, MotionBlurredEdgeHasTheWidthTheExposureAndMotionGive) {
  const camera::PinholeCamera cam = testing::stereo_camera();
  const PinholeRenderer r(cam, world());
  const double h = 4.0;
  RenderState s;
  s.noise_sigma = 0;
  s.blur_sigma_px = 0;
  s.world_T_camera = down_pose(h, 0);
  // The mark's cross: its north arm (0.2 m = 13.9 px wide) is a white bar on the dark pad,
  // vertical in the image; its left edge is a rising edge along +u at cu - 6.9 px.
  s.targets.push_back({Target::Kind::ground_mark, Vec3(0, 0, 0), 0});
  const int u0 = 160 - 25, u1 = 160, v0 = 120 - 30, v1 = 120 - 12;
  const std::vector<double> still = row_profile(r.render(s), u0, u1, v0, v1);
  const double w_still = rise_width(still, 6);
  // The still frame's plateaus, and the edge where the model projects the arm's side (0.1 m west
  // of the mark's centre), in the profile's index.
  const double lo = still.front(), hi = still.back();
  const auto edge_px = cam.project(s.world_T_camera.inverse() * Vec3(0, -0.1, 0));
  ASSERT_TRUE(edge_px);
  const double edge = edge_px->x() - u0;
  for (const double blur_px : {1.0, 2.5, 5.0}) {
    // A camera moving east at v m/s during an exposure T moves the ground by fu v T / h px.
    const double speed_mps = 1.5;
    const double exposure_s = blur_px * h / (cam.fu * speed_mps);
    const int n = 40;
    s.exposure_world_T_camera.clear();
    for (int k = 0; k < n; ++k) {
      const double t = ((k + 0.5) / n - 0.5) * exposure_s;
      s.exposure_world_T_camera.push_back(down_pose(h, speed_mps * t));
    }
    const std::vector<double> blurred = row_profile(r.render(s), u0, u1, v0, v1);
    const double measured = rise_width(blurred, 6);

    const double expected = rise_width(ideal_blurred_step(still.size(), edge, lo, hi, blur_px), 6);
    std::printf(
        "motion blur %.1f px (exposure %.2f ms at %.1f m/s, h %.0f m): 10-90 %% width "
        "%.3f px, expected %.3f px (still %.3f px, edge at %.2f; a box alone: 0.8 L = "
        "%.2f px)\n",
        blur_px, exposure_s * 1e3, speed_mps, h, measured, expected, w_still, edge, 0.8 * blur_px);
    EXPECT_NEAR(measured, expected, 0.05);
    EXPECT_GT(measured, 0.8 * blur_px - 0.1);
  }
}

TEST(CameraEffects, ShotAndReadNoiseHaveTheModelDeviationOnAFlatPatch) {
  for (const double read : {0.0, 2.0, 6.0}) {
    for (const double shot : {0.0, 0.1, 0.5}) {
      if (read == 0 && shot == 0) continue;
      for (const int level : {30, 100, 200}) {
        cv::Mat img(240, 320, CV_8UC3, cv::Scalar::all(level));
        add_shot_and_read_noise(img, 7, read, shot);
        cv::Scalar mean, sd;
        cv::meanStdDev(img.reshape(1), mean, sd);
        const double model = std::sqrt(read * read + shot * level);
        EXPECT_NEAR(sd[0], model, 0.05 * model) << "read " << read << " shot " << shot;
        EXPECT_NEAR(mean[0], level, 0.05);
        if (level == 100) {
          std::printf("noise read %.0f shot %.1f at %d: sd %.3f, model %.3f\n", read, shot, level,
                      sd[0], model);
        }
      }
    }
  }
}

TEST(CameraEffects, RenderedShotNoiseFollowsTheSignal) {
  const PinholeRenderer r(testing::stereo_camera(), world());
  RenderState s;
  s.world_T_camera = down_pose(5, 0);
  s.noise_sigma = 0;
  s.blur_sigma_px = 0;
  const cv::Mat clean = r.render(s);
  s.noise_sigma = 4;
  s.shot_noise_gain = 0.2;
  const cv::Mat noisy = r.render(s);
  // Bin the bytes by their clean value; each bin's deviation is the model's at that value.
  for (int lo = 20; lo < 140; lo += 40) {
    double sum = 0, sum2 = 0;
    int n = 0;
    for (std::size_t i = 0; i < clean.total() * 3; ++i) {
      if (clean.data[i] < lo || clean.data[i] >= lo + 40) continue;
      const double d = noisy.data[i] - clean.data[i];
      sum += d;
      sum2 += d * d;
      ++n;
    }
    if (n < 2000) continue;
    const double mid = lo + 20;
    const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
    const double model = std::sqrt(16 + 0.2 * mid);
    std::printf("rendered noise, grey %d..%d (%d bytes): sd %.3f, model %.3f\n", lo, lo + 40, n, sd,
                model);
    EXPECT_NEAR(sd, model, 0.05 * model);
  }
}

TEST(CameraEffects, VignettingFalloffAtTheCornerIsTheModel) {
  const camera::PinholeCamera cam = testing::stereo_camera();
  // cos^4 of the corner ray's angle: tan theta = r / f.
  const double r_corner = std::hypot(159.5, 119.5);
  const double cos_t = std::cos(std::atan(r_corner / cam.fu));
  const cv::Mat cos4 = vignetting_map(cam, {Vignetting::Model::cos4, 1.0});
  EXPECT_NEAR(cos4.at<float>(0, 0), std::pow(cos_t, 4), 1e-6);
  EXPECT_NEAR(cos4.at<float>(239, 319), std::pow(cos_t, 4), 1e-6);
  const cv::Mat weak = vignetting_map(cam, {Vignetting::Model::cos4, 0.5});
  EXPECT_NEAR(weak.at<float>(0, 0), 1 - 0.5 * (1 - std::pow(cos_t, 4)), 1e-6);
  const cv::Mat poly = vignetting_map(cam, {Vignetting::Model::polynomial, 1, -0.3, -0.1});
  EXPECT_NEAR(poly.at<float>(0, 0), 0.6, 1e-6);      // rho = 1 at the corner
  EXPECT_NEAR(poly.at<float>(120, 160), 1.0, 1e-4);  // the centre
  std::printf(
      "vignetting at the corner: cos4 %.4f (cos^4(%.2f deg)), strength 0.5 %.4f, "
      "polynomial -0.3, -0.1: %.4f\n",
      cos4.at<float>(0, 0), std::acos(cos_t) * 180 / M_PI, weak.at<float>(0, 0),
      poly.at<float>(0, 0));
  EXPECT_TRUE(vignetting_map(cam, {}).empty());

  // Through the renderer: an 8x8 corner patch is darkened by the map's mean gain there.
  const PinholeRenderer r(cam, world());
  RenderState s;
  s.world_T_camera = down_pose(5, 0);
  s.noise_sigma = 0;
  s.blur_sigma_px = 0;
  const cv::Mat clean = r.render(s);
  s.vignetting = cos4;
  const cv::Mat dark = r.render(s);
  const cv::Rect corner(0, 0, 16, 16), centre(152, 112, 16, 16);
  const double ratio = cv::mean(dark(corner))[1] / cv::mean(clean(corner))[1];
  const double model = cv::mean(cos4(corner))[0];
  std::printf("rendered corner 16x16: ratio %.4f, model %.4f; centre ratio %.4f\n", ratio, model,
              cv::mean(dark(centre))[1] / cv::mean(clean(centre))[1]);
  EXPECT_NEAR(ratio, model, 0.01);
  EXPECT_NEAR(cv::mean(dark(centre))[1] / cv::mean(clean(centre))[1], 1.0, 0.005);
}

double psnr(const cv::Mat& a, const cv::Mat& b) {
  return cv::PSNR(a, b);
}

TEST(CameraEffects, JpegAtQualityQChangesTheImageAsOpenCvsCodecDoes) {
  const PinholeRenderer r(testing::stereo_camera(), world());
  RenderState s;
  s.world_T_camera = down_pose(4, 0);
  const cv::Mat img = r.render(s);
  struct Band {
    int q;
    double lo, hi;  // dB
  };
  double last = 0;
  for (const Band b : {Band{20, 29, 35}, Band{50, 32, 38}, Band{75, 34, 40}, Band{95, 37, 44}}) {
    cv::Mat ours;
    jpeg_round_trip(img, ours, b.q);
    std::vector<std::uint8_t> buf;
    cv::imencode(".jpg", img, buf, {cv::IMWRITE_JPEG_QUALITY, b.q});
    const cv::Mat theirs = cv::imdecode(buf, cv::IMREAD_COLOR);
    const double p = psnr(img, ours), q = psnr(img, theirs);
    std::printf("JPEG q %d: PSNR %.2f dB (OpenCV's codec %.2f dB, %zu bytes)\n", b.q, p, q,
                buf.size());
    EXPECT_GT(p, b.lo);
    EXPECT_LT(p, b.hi);
    EXPECT_NEAR(p, q, 1.5);
    EXPECT_GT(p, last);
    last = p;
  }
  // Through the renderer, last in the chain; deterministic.
  s.jpeg_quality = 50;
  const cv::Mat a = r.render(s), b2 = r.render(s);
  EXPECT_EQ(cv::norm(a, b2, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, img, cv::NORM_INF), 0);
}

TEST(CameraEffects, DefaultsAndNeutralValuesLeaveTheFrameUnchanged) {
  const PinholeRenderer r(testing::stereo_camera(), world());
  RenderState s;
  s.world_T_camera = down_pose(4, 0);
  s.noise_seed = 3;
  const cv::Mat plain = r.render(s);
  // One pose is a still frame; offset 0, shot 0 and JPEG 0 are no-ops.
  s.exposure_world_T_camera = {s.world_T_camera};
  s.offset = 0.2;  // rounds to 0 grey levels
  EXPECT_EQ(cv::norm(plain, r.render(s), cv::NORM_INF), 0);
  // Two identical poses average to the same frame.
  s.exposure_world_T_camera = {s.world_T_camera, s.world_T_camera};
  EXPECT_EQ(cv::norm(plain, r.render(s), cv::NORM_INF), 0);
  // The offset raises every byte by its grey levels.
  s.exposure_world_T_camera.clear();
  s.offset = 10;
  cv::Mat raised = r.render(s);
  EXPECT_NEAR(cv::mean(raised)[1] - cv::mean(plain)[1], 10, 0.2);
}

}  // namespace
}  // namespace vireo::render
