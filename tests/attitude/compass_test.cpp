// The compass's shift search on exact synthetic panoramas, FFT against the brute-force eq. 8,
// and the whole compass on frames painted by an independent renderer (sign and size of yaw).
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <complex>
#include <random>

#include "attitude/compass.h"
#include "attitude/synthetic.h"

namespace vireo::attitude {
namespace {

using geometry::rad;

// A smooth random panorama (band-limited rows), and the same shifted by `s` columns exactly
// (Fourier shift): out(h, j + s) = in(h, j).
void panoramas(int h, int w, double s, cv::Mat& key, cv::Mat& cur, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  key.create(h, w, CV_32F);
  cur.create(h, w, CV_32F);
  const int kmax = w / 6;
  for (int i = 0; i < h; ++i) {
    std::vector<std::complex<double>> c(kmax + 1);
    for (int k = 1; k <= kmax; ++k) c[k] = {g(rng) / std::sqrt(k), g(rng) / std::sqrt(k)};
    for (int j = 0; j < w; ++j) {
      double a = 0, b = 0;
      for (int k = 1; k <= kmax; ++k) {
        const double t = 2 * M_PI * k / w;
        a += std::real(c[k] * std::polar(1.0, t * j));
        b += std::real(c[k] * std::polar(1.0, t * (j - s)));
      }
      key.at<float>(i, j) = static_cast<float>(a);
      cur.at<float>(i, j) = static_cast<float>(b);
    }
  }
}

TEST(CompassMatch, FindsAKnownFractionalShift) {
  for (double s : {0.0, 0.25, 3.4, -7.75, 41.5, -120.1}) {
    cv::Mat key, cur;
    panoramas(16, 360, s, key, cur, 5);
    const ShiftMatch m = match_shift_fft(cur, key);
    EXPECT_NEAR(m.shift_cols, s, 0.05) << s;
    EXPECT_GT(m.score, 0.95) << s;
  }
}

TEST(CompassMatch, FftAgreesWithTheBruteForceEq8) {
  for (double s : {1.3, -55.6, 170.2}) {
    for (int w : {360, 512}) {
      cv::Mat key, cur;
      panoramas(12, w, s, key, cur, 9);
      cv::Mat noise(cur.size(), CV_32F);
      cv::randn(noise, 0, 0.3);
      cur += noise;
      const ShiftMatch f = match_shift_fft(cur, key), b = match_shift_brute(cur, key);
      EXPECT_EQ(f.peak_col, b.peak_col);
      EXPECT_NEAR(f.shift_cols, b.shift_cols, 1e-3);
      EXPECT_NEAR(f.score, b.score, 1e-4);
      EXPECT_NEAR(f.shift_cols, s, 0.1);
    }
  }
}

TEST(CompassMatch, PreparedPanoramaIsZeroMeanAndIgnoresUnusableSamples) {
  cv::Mat p(3, 64, CV_32F, cv::Scalar(7)), u(3, 64, CV_8UC1, cv::Scalar(1));
  p.at<float>(1, 5) = 1000;
  u.at<std::uint8_t>(1, 5) = 0;
  const double e = prepare_panorama(p, u, 0);
  EXPECT_NEAR(e, 0, 1e-9);
  EXPECT_EQ(p.at<float>(1, 5), 0);
  cv::Mat q(3, 64, CV_32F, cv::Scalar(3)), v(3, 64, CV_8UC1, cv::Scalar(1));
  EXPECT_NEAR(prepare_panorama(q, v, 8), 0, 1e-6);  // a constant has no high-pass content
}

// Frames of the independent renderer at a yaw sequence with roll and pitch, through the compass.
class PaintedCompass : public ::testing::TestWithParam<int> {};

TEST_P(PaintedCompass, YawIsPositiveTurningRightAndMatchesTheTruth) {
  const camera::OmniCamera cam = camera::paper_omni_camera();
  const cv::Mat mask = test::ring_mask(cam, 40, 235, 4);
  VisualCompass compass(cam, geometry::Pose::Identity(), mask);
  const test::Painter paint = test::scheme_painter(GetParam());
  const double yaws_deg[] = {0, 2.6, 7.3, 15.1, 40.4, 95.2, 181.7, 270.3, 350.9, 372.5};
  int k = 0;
  for (double yaw_deg : yaws_deg) {
    const geometry::EulerZyx e{rad(12 * std::sin(k)), rad(-8 * std::cos(k)), rad(yaw_deg)};
    const cv::Mat img =
        test::paint_omni(cam, geometry::rotation_from_euler(e), paint, 40, 235, 2.0, 100 + k);
    const CompassEstimate c = compass.update(img, geometry::EulerZyx{e.roll_rad, e.pitch_rad, 0});
    ASSERT_TRUE(c.valid) << yaw_deg << ": " << c.reason;
    EXPECT_NEAR(geometry::deg(c.yaw_rad), yaw_deg, 0.25) << "frame " << k;
    ++k;
  }
}

INSTANTIATE_TEST_SUITE_P(Schemes, PaintedCompass, ::testing::Values(0, 1));

}  // namespace
}  // namespace vireo::attitude
