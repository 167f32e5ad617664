/// @file
/// Synthetic sequences with exact truth for the tracker tests and the benchmark: procedural
/// texture, sub-pixel translations (cv::warpAffine), a target pasted onto a background.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace vireo::tracking::testing {

/// Band-limited noise texture (CV_8UC1) with full contrast: a sum of blurred noise octaves.
inline cv::Mat texture(cv::Size size, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat acc(size, CV_32F, cv::Scalar(0));
  for (double sigma : {1.2, 3.0, 8.0}) {
    cv::Mat n(size, CV_32F);
    rng.fill(n, cv::RNG::NORMAL, 0, 1);
    cv::GaussianBlur(n, n, cv::Size(), sigma);
    cv::normalize(n, n, 0, 1, cv::NORM_MINMAX);
    acc += n;
  }
  cv::Mat out;
  cv::normalize(acc, acc, 20, 235, cv::NORM_MINMAX);
  acc.convertTo(out, CV_8U);
  return out;
}

/// `image` translated by (dx, dy) px: content at p moves to p + (dx, dy). Bilinear.
inline cv::Mat shifted(const cv::Mat& image, double dx, double dy) {
  cv::Mat out;
  const cv::Matx23d m(1, 0, dx, 0, 1, dy);
  cv::warpAffine(image, out, m, image.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

/// `target` (w x h) pasted onto a copy of `background` with its centre at `centre_px`
/// (sub-pixel, pixel (0, 0) = centre of the top-left pixel) and scaled by `scale`.
inline cv::Mat compose(const cv::Mat& background, const cv::Mat& target, cv::Point2d centre_px,
                       double scale = 1.0) {
  cv::Mat out = background.clone();
  const double hx = (target.cols - 1) / 2.0, hy = (target.rows - 1) / 2.0;
  const cv::Matx23d m(scale, 0, centre_px.x - scale * hx, 0, scale, centre_px.y - scale * hy);
  cv::warpAffine(target, out, m, out.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  return out;
}

/// Adds Gaussian sensor noise of `sigma` grey levels (deterministic for a seed).
inline void add_noise(cv::Mat& image, double sigma, std::uint64_t seed) {
  if (sigma <= 0) return;
  cv::RNG rng(seed);
  cv::Mat n(image.size(), CV_16S);
  rng.fill(n, cv::RNG::NORMAL, 0, sigma);
  cv::Mat wide;
  image.convertTo(wide, CV_16S);
  wide += n;
  wide.convertTo(image, CV_8U);
}

/// A box of size (w, h) centred on `c` (tracker convention: centre = x + (w - 1) / 2).
inline cv::Rect2d box_at(cv::Point2d c, double w, double h) {
  return {c.x - (w - 1) / 2, c.y - (h - 1) / 2, w, h};
}

}  // namespace vireo::tracking::testing
