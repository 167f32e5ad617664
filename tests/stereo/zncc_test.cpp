// ZNCC on crafted patches, the parabola peak, the left/right double check and the sub-pixel
// disparity on images with known shifts.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>

#include "stereo/match.h"
#include "stereo/zncc.h"

namespace vireo::stereo {
namespace {

cv::Mat random_texture(int w, int h, unsigned seed, double blur = 1.0) {
  cv::Mat img(h, w, CV_8UC1);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(0, 255);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) img.at<unsigned char>(v, u) = static_cast<unsigned char>(d(rng));
  cv::GaussianBlur(img, img, cv::Size(0, 0), blur);
  cv::normalize(img, img, 0, 255, cv::NORM_MINMAX);
  return img;
}

TEST(Zncc, IsOneForGainAndOffsetAndMinusOneInverted) {
  const cv::Mat a = random_texture(20, 20, 1);
  cv::Mat b;
  a.convertTo(b, CV_8UC1, 0.5, 40);  // darker, offset
  cv::Mat inv = 255 - a;
  const int r = 4, n = patch_size(r);
  std::vector<float> pa(n), pb(n), pi(n);
  ASSERT_TRUE(normalized_patch(a, 10, 10, r, 1, pa.data()));
  ASSERT_TRUE(normalized_patch(b, 10, 10, r, 1, pb.data()));
  ASSERT_TRUE(normalized_patch(inv, 10, 10, r, 1, pi.data()));
  EXPECT_NEAR(zncc(pa.data(), pa.data(), n), 1.0, 1e-5);
  EXPECT_GT(zncc(pa.data(), pb.data(), n), 0.99);  // rounding of the 8-bit copy
  EXPECT_NEAR(zncc(pa.data(), pi.data(), n), -1.0, 1e-5);
  const auto at = zncc_at(pa.data(), b, 10, 10, r, 1);
  ASSERT_TRUE(at.has_value());
  EXPECT_NEAR(*at, zncc(pa.data(), pb.data(), n), 1e-5);
  // A different place of the texture is uncorrelated.
  const auto other = zncc_at(pa.data(), a, 5, 14, r, 1);
  ASSERT_TRUE(other.has_value());
  EXPECT_LT(std::abs(*other), 0.6);
}

TEST(Zncc, RejectsFlatPatchesAndTheBorder) {
  const cv::Mat flat(20, 20, CV_8UC1, cv::Scalar(128));
  const int r = 4;
  std::vector<float> p(patch_size(r));
  EXPECT_FALSE(normalized_patch(flat, 10, 10, r, 1, p.data()));
  const cv::Mat a = random_texture(20, 20, 2);
  EXPECT_FALSE(normalized_patch(a, 3, 10, r, 1, p.data()));   // leaves the image
  EXPECT_FALSE(normalized_patch(a, 10, 16, r, 1, p.data()));  // v + r = 20
  ASSERT_TRUE(normalized_patch(a, 10, 10, r, 1, p.data()));
  EXPECT_FALSE(zncc_at(p.data(), flat, 10, 10, r, 1).has_value());
}

TEST(Zncc, ParabolaPeakFindsTheVertex) {
  // Samples of -(x - 0.3)^2 at -1, 0, 1.
  auto f = [](double x) { return -(x - 0.3) * (x - 0.3); };
  const auto p = parabola_peak(f(-1), f(0), f(1));
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(*p, 0.3, 1e-12);
  EXPECT_FALSE(parabola_peak(1, 0.5, 0.2).has_value());  // not a maximum at the centre
  EXPECT_FALSE(parabola_peak(0.5, 0.5, 0.5).has_value());
}

/// A rectified pair of an analytic texture (a sum of oriented sinusoids, so the sub-pixel shift
/// is exact, not an interpolation): right(u, v) = left(u + d, v).
void shifted_pair(double d, cv::Mat& left, cv::Mat& right) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(0, 2 * M_PI), freq(0.15, 0.9);
  struct Wave {
    double kx, ky, phase, amp;
  };
  std::vector<Wave> waves;
  for (int k = 0; k < 24; ++k) {
    const double a = ang(rng), f = freq(rng);
    waves.push_back({f * std::cos(a), f * std::sin(a), ang(rng), 8 + 4 * std::sin(k)});
  }
  auto render = [&](double shift) {
    cv::Mat img(120, 160, CV_8UC1);
    for (int v = 0; v < img.rows; ++v)
      for (int u = 0; u < img.cols; ++u) {
        double s = 128;
        for (const auto& w : waves) s += w.amp * std::sin(w.kx * (u + shift) + w.ky * v + w.phase);
        img.at<unsigned char>(v, u) = cv::saturate_cast<unsigned char>(s);
      }
    return img;
  };
  left = render(0);
  right = render(d);
}

TEST(StereoMatch, RecoversAKnownSubPixelDisparity) {
  for (double d : {4.0, 6.25, 9.5, 12.8}) {
    cv::Mat l, r;
    shifted_pair(d, l, r);
    CornerConfig cc;
    CornerScratch cs;
    Features fl, fr;
    detect_features(l, cc, fl, cs);
    detect_features(r, cc, fr, cs);
    MatchConfig mc;
    mc.max_disparity_px = 20;
    MatchScratch ms;
    std::vector<StereoMatch> out;
    match_stereo(fl, fr, l, r, mc, cc.min_patch_sigma, ms, out);
    ASSERT_GT(out.size(), 30u) << "d = " << d;
    int good = 0;
    double sum = 0;
    for (const auto& m : out) {
      if (std::abs(m.disparity_px - d) >= 0.1) continue;
      ++good;
      sum += m.disparity_px - d;
    }
    EXPECT_GT(good, 0.95 * out.size()) << "d = " << d;
    EXPECT_LT(std::abs(sum / good), 0.01) << "d = " << d;  // little pixel locking
  }
}

TEST(StereoMatch, DoubleCheckDropsAmbiguousMatches) {
  // First the disparity range: of two identical left features only the one at a positive
  // disparity may pair with the right copy.
  const cv::Mat blob = random_texture(9, 9, 3, 0.7);
  cv::Mat left(40, 80, CV_8UC1, cv::Scalar(100)), right(40, 80, CV_8UC1, cv::Scalar(100));
  blob.copyTo(left(cv::Rect(40, 16, 9, 9)));
  blob.copyTo(left(cv::Rect(60, 16, 9, 9)));
  blob.copyTo(right(cv::Rect(50, 16, 9, 9)));
  Features fl, fr;
  fl.radius = fr.radius = 4;
  auto add = [](Features& f, const cv::Mat& img, float u, float v) {
    f.px.emplace_back(u, v);
    f.patches.resize(f.px.size() * patch_size(4));
    f.valid.push_back(normalized_patch(img, static_cast<int>(u), static_cast<int>(v), 4, 1,
                                       f.patches.data() + (f.px.size() - 1) * patch_size(4)));
  };
  add(fl, left, 44, 20);  // disparity -10: outside the range, no partner
  add(fl, left, 64, 20);  // disparity 10 to the right copy
  add(fr, right, 54, 20);
  MatchConfig mc;
  mc.max_disparity_px = 20;
  mc.min_disparity_px = 1;
  MatchScratch ms;
  std::vector<StereoMatch> out;
  match_stereo(fl, fr, left, right, mc, 1, ms, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].left, 1);
  EXPECT_NEAR(out[0].disparity_px, 10, 0.05);

  // Then the double check: both left copies reach the right one (disparities 10 and 20) and
  // both pick it; the right one picks only one of them back, so the other is dropped.
  fl = Features{};
  fl.radius = 4;
  cv::Mat left2(40, 100, CV_8UC1, cv::Scalar(100)), right2(40, 100, CV_8UC1, cv::Scalar(100));
  blob.copyTo(left2(cv::Rect(60, 16, 9, 9)));
  blob.copyTo(left2(cv::Rect(70, 16, 9, 9)));
  blob.copyTo(right2(cv::Rect(50, 16, 9, 9)));
  add(fl, left2, 64, 20);
  add(fl, left2, 74, 20);
  fr = Features{};
  fr.radius = 4;
  add(fr, right2, 54, 20);
  match_stereo(fl, fr, left2, right2, mc, 1, ms, out);
  // Exactly one left corner is the right corner's best: the other is rejected by the check.
  ASSERT_EQ(out.size(), 1u);
}

TEST(StereoMatch, DenseCheckDropsAPairWhoseTruePartnerWasNotDetected) {
  // The right image holds the left feature's true partner at disparity 12 (not detected as a
  // corner) and a noisy copy at disparity 30 (detected): the corner pair is mutual but wrong.
  const cv::Mat blob = random_texture(9, 9, 11, 0.7);
  cv::Mat noisy = blob.clone();
  cv::Mat n(9, 9, CV_8SC1);
  cv::randn(n, 0, 25);
  cv::add(noisy, n, noisy, cv::noArray(), CV_8UC1);
  cv::Mat left(40, 120, CV_8UC1, cv::Scalar(100)), right(40, 120, CV_8UC1, cv::Scalar(100));
  blob.copyTo(left(cv::Rect(80, 16, 9, 9)));
  blob.copyTo(right(cv::Rect(68, 16, 9, 9)));
  noisy.copyTo(right(cv::Rect(50, 16, 9, 9)));
  Features fl, fr;
  fl.radius = fr.radius = 4;
  auto add = [](Features& f, const cv::Mat& img, float u, float v) {
    f.px.emplace_back(u, v);
    f.patches.resize(f.px.size() * patch_size(4));
    f.valid.push_back(normalized_patch(img, static_cast<int>(u), static_cast<int>(v), 4, 1,
                                       f.patches.data() + (f.px.size() - 1) * patch_size(4)));
  };
  add(fl, left, 84, 20);
  add(fr, right, 54, 20);                                          // only the copy
  ASSERT_GT(zncc(fl.patch(0), fr.patch(0), patch_size(4)), 0.8f);  // a plausible match
  MatchConfig mc;
  mc.min_disparity_px = 1;
  mc.max_disparity_px = 40;
  mc.gradient_iterations = 0;
  MatchScratch ms;
  std::vector<StereoMatch> out;
  match_stereo(fl, fr, left, right, mc, 1, ms, out);
  ASSERT_EQ(out.size(), 1u);  // without the dense check: accepted, wrong
  EXPECT_NEAR(out[0].disparity_px, 30, 0.5);
  mc.unique_margin = 0;
  match_stereo(fl, fr, left, right, mc, 1, ms, out);
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace vireo::stereo
