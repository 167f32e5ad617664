// The frame's noise estimate (Immerkaer, and its per-block low quantile), the smoothing's effect
// on white noise, and corner selection under sigma 6 noise (issue 19): textured corners kept,
// flat noisy ground not matched.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "sim/rig.h"
#include "sim/source.h"
#include "stereo/height.h"
#include "stereo/noise.h"

namespace vireo::stereo {
namespace {

/// `base` (CV_8UC1, or a constant grey when empty) plus white Gaussian noise of `sigma`.
cv::Mat with_noise(const cv::Mat& base, double sigma, unsigned seed) {
  cv::Mat f;
  base.convertTo(f, CV_32F);
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, static_cast<float>(sigma));
  for (int v = 0; v < f.rows; ++v)
    for (int u = 0; u < f.cols; ++u) f.at<float>(v, u) += n(rng);
  cv::Mat out;
  f.convertTo(out, CV_8UC1);  // rounds and clips
  return out;
}

/// A smooth field (a ramp and a slow wave: what the Laplacian difference cancels) of 320 x 240.
cv::Mat smooth_field() {
  cv::Mat img(240, 320, CV_8UC1);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u)
      img.at<unsigned char>(v, u) =
          static_cast<unsigned char>(60 + 0.25 * u + 0.2 * v + 10 * std::sin(u / 40.0));
  return img;
}

/// Strong texture: random bytes blurred over ~1 px, stretched to 0..255.
cv::Mat texture(int w, int h, unsigned seed) {
  cv::Mat img(h, w, CV_8UC1);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(0, 255);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) img.at<unsigned char>(v, u) = static_cast<unsigned char>(d(rng));
  cv::GaussianBlur(img, img, cv::Size(0, 0), 0.7);
  cv::normalize(img, img, 20, 230, cv::NORM_MINMAX);
  return img;
}

double stddev(const cv::Mat& m, cv::Rect r) {
  cv::Scalar mean, sd;
  cv::meanStdDev(m(r), mean, sd);
  return sd[0];
}

TEST(NoiseEstimate, ImmerkaerRecoversAKnownSigma) {
  for (double sigma : {2.0, 4.0, 6.0, 9.0}) {
    const double expected = std::sqrt(sigma * sigma + 1.0 / 12);  // plus the 8-bit rounding
    const double flat = estimate_noise_sigma(with_noise(cv::Mat(240, 320, CV_8UC1, 100), sigma, 1));
    const double ramp = estimate_noise_sigma(with_noise(smooth_field(), sigma, 2));
    EXPECT_NEAR(flat, expected, 0.1 * expected) << sigma;
    EXPECT_NEAR(ramp, expected, 0.1 * expected) << sigma;
  }
  EXPECT_EQ(estimate_noise_sigma(cv::Mat(240, 320, CV_8UC1, 100)), 0.0);
  EXPECT_EQ(estimate_noise_sigma(cv::Mat(2, 2, CV_8UC1, 100)), 0.0);
}

TEST(NoiseEstimate, BlocksReadTheNoiseOnTheFlattestGroundBesideTexture) {
  // Half the frame strongly textured, half smooth: the whole-frame estimate reads the texture,
  // the blocks' low quantile the noise.
  cv::Mat base = smooth_field();
  texture(160, 240, 3).copyTo(base(cv::Rect(0, 0, 160, 240)));
  std::vector<double> scratch;
  const NoiseConfig c;
  for (double sigma : {2.0, 4.0, 6.0}) {
    const cv::Mat img = with_noise(base, sigma, 4);
    const double expected = std::sqrt(sigma * sigma + 1.0 / 12);
    EXPECT_NEAR(estimate_frame_noise(img, c, scratch), expected, 0.1 * expected) << sigma;
    EXPECT_GT(estimate_noise_sigma(img), 1.3 * expected) << sigma;  // texture leaks in
    // On pure noise too; and the bias constant is what the quantile reads there (within 3 %).
    const cv::Mat pure = with_noise(cv::Mat(240, 320, CV_8UC1, 100), sigma, 5);
    EXPECT_NEAR(estimate_frame_noise(pure, c, scratch), expected, 0.1 * expected) << sigma;
    EXPECT_NEAR(estimate_noise_sigma_blocks(pure, c.block_px, c.quantile, scratch) / expected,
                c.block_bias, 0.03)
        << sigma;
  }
}

TEST(NoiseEstimate, SmoothingScalesWhiteNoiseByItsFactor) {
  cv::Mat scratch;
  for (int k : {3, 5}) {
    cv::Mat img = with_noise(cv::Mat(240, 320, CV_8UC1, 100), 6, 6);
    smooth_binomial(img, k, scratch);
    const double expected = 6 * smoothing_noise_factor(k);  // 2.25 and 1.64
    EXPECT_NEAR(stddev(img, cv::Rect(4, 4, 312, 232)), expected, 0.1 * expected) << k;
  }
  EXPECT_EQ(smoothing_noise_factor(1), 1.0);
}

TEST(NoiseEstimate, KernelFollowsTheNoise) {
  const NoiseConfig c;
  EXPECT_EQ(smoothing_kernel_for(2.0, c), 0);  // clean frames are used as they are
  EXPECT_EQ(smoothing_kernel_for(4.2, c), 3);  // stereo-survey-real
  EXPECT_EQ(smoothing_kernel_for(7.0, c), 5);  // 3x3 would leave 2.6
  NoiseConfig never = c;
  never.smooth_above_sigma = -1;
  EXPECT_EQ(smoothing_kernel_for(7.0, never), 0);
}

/// A rectified pair of the simulator's rig: a textured stripe on the left (fewer cells than
/// max_corners, so the rest of the corners come from elsewhere), the rest flat grey 100 (a
/// textureless field, which sets the median cap); the right image is the left shifted by
/// `disparity` px (right u = left u - disparity); noise `sigma` on each.
struct HalfFlatPair {
  cv::Mat left, right;
};

constexpr int kTexturedPx = 60;

HalfFlatPair half_flat_pair(int disparity, double sigma) {
  cv::Mat base(240, 320 + disparity, CV_8UC1, cv::Scalar(100));
  texture(kTexturedPx + disparity, 240, 7)
      .copyTo(base(cv::Rect(0, 0, kTexturedPx + disparity, 240)));
  HalfFlatPair p;
  p.left = with_noise(base(cv::Rect(0, 0, 320, 240)).clone(), sigma, 8);
  p.right = with_noise(base(cv::Rect(disparity, 0, 320, 240)).clone(), sigma, 9);
  return p;
}

StereoRig simulator_rig() {
  const auto cams = sim::default_rig(sim::RigParams{}, sim::PanTiltParams{});
  auto r = make_rig(sim::camera_info(cams[1], {}, {}), sim::camera_info(cams[2], {}, {}));
  EXPECT_TRUE(r.ok());
  return *r;
}

struct CornerCount {
  int textured = 0, flat = 0;  ///< valid corners (patches that will be matched), patch all on
                               ///< the texture or all on the flat field
  int matched = 0, wrong = 0;  ///< stereo matches; off the true disparity by > 1 px
};

CornerCount count(StereoHeight& h, const HalfFlatPair& p, int disparity) {
  h.estimate(p.left, p.right);
  CornerCount c;
  const Features& f = h.left_features();
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.valid[i] && f.px[i].x < kTexturedPx - 5) ++c.textured;
    if (f.valid[i] && f.px[i].x > kTexturedPx + 5) ++c.flat;
  }
  for (const auto& m : h.matches()) {
    ++c.matched;
    if (std::abs(m.disparity_px - disparity) > 1) ++c.wrong;
  }
  return c;
}

TEST(NoiseEstimate, CornersUnderSigma6NoiseAreTexturedNotFlat) {
  const int d = 6;
  const HalfFlatPair p = half_flat_pair(d, 6);
  StereoHeight with(simulator_rig());
  HeightConfig fixed;
  fixed.noise.smooth_above_sigma = -1;  // before issue 19: raw pixels, threshold 3 grey levels
  fixed.noise.patch_sigma_per_noise = 0;
  StereoHeight without(simulator_rig(), fixed);
  const CornerCount a = count(with, p, d), b = count(without, p, d);
  std::cout << "noise-relative: " << a.textured << " textured, " << a.flat << " flat, " << a.matched
            << " matches (" << a.wrong << " wrong); fixed: " << b.textured << " textured, "
            << b.flat << " flat, " << b.matched << " matches (" << b.wrong << " wrong)\n";
  // The fixed threshold keeps the flat field's noise as corners; the noise-relative one does not.
  EXPECT_GT(b.flat, b.textured / 4);
  EXPECT_LE(a.flat, a.textured / 20);
  EXPECT_GT(a.textured, 200);
  // And the matches are on the texture, at the true disparity.
  EXPECT_GT(a.matched, 150);
  EXPECT_LE(a.wrong, a.matched / 50);
}

}  // namespace
}  // namespace vireo::stereo
