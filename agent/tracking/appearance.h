/// @file
/// Appearance pieces of the tracker: sampling a patch under a (sub-pixel, scaled) box, ZNCC of two
/// patches, and the re-acquisition search (cv::matchTemplate, TM_CCOEFF_NORMED).
///
/// Box convention: a patch of size (w, h) centred at c covers the image points
/// c + scale * (x - (w - 1) / 2, y - (h - 1) / 2) for patch pixels (x, y); pixel (0, 0) is the
/// centre of the top-left pixel (as camera::PinholeCamera).
#pragma once

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

namespace vireo::tracking {

/// Samples `out` (CV_8UC1, `size`) from `grey` (CV_8UC1) around `centre_px`, bilinear, border
/// replicated. Reuses `out`'s buffer.
void sample_patch(const cv::Mat& grey, const cv::Point2d& centre_px, double scale, cv::Size size,
                  cv::Mat& out);

/// Zero-mean normalised cross-correlation of two CV_8UC1 patches of the same size, in [-1, 1];
/// 0 when either is flat (no evidence either way).
double zncc(const cv::Mat& a, const cv::Mat& b);

struct SearchHit {
  cv::Point2d centre_px;  ///< centre of the best match (sub-pixel)
  double score = -1;      ///< TM_CCOEFF_NORMED peak; -1 = the window did not fit
};

/// Scratch buffers of the search (kept by the caller to avoid reallocation).
struct SearchScratch {
  cv::Mat window_half, templ_half, response;
};

/// Best match of `templ` whose centre lies within `radius_px` (a square) of `around_px`. Windows
/// much larger than the template are searched at half resolution first, and the three best coarse
/// peaks refined at full resolution.
SearchHit search_template(const cv::Mat& grey, const cv::Mat& templ, const cv::Point2d& around_px,
                          double radius_px, SearchScratch& scratch);

}  // namespace vireo::tracking
