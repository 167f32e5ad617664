/// @file
/// Stereo correspondences on a rectified pair: corners of the left image matched to corners of the
/// right image by ZNCC inside the epipolar band (same row +- band) and a disparity range, kept
/// only when the match is mutual (left->right best and right->left best: the double check), then
/// refined to sub-pixel disparity by a parabola through the ZNCC curve along the row.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "stereo/zncc.h"

namespace vireo::stereo {

struct MatchConfig {
  double min_disparity_px = 1.0;  ///< nearest depth = fb / max, farthest = fb / min
  double max_disparity_px = 48.0;
  int band_rows = 1;  ///< epipolar band: rows v-band..v+band
  float min_zncc = 0.8f;
  int refine_radius_px = 2;  ///< dense ZNCC search around the corner match, px
  /// Gauss-Newton steps of the gradient (Lucas-Kanade) refinement after the parabola; 0 = the
  /// parabola alone, which locks towards integer disparities (~0.05 px, docs/stereo.md).
  int gradient_iterations = 4;
  /// Dense check along the row: the match is dropped when a disparity more than 2 px away, anywhere
  /// in the range, scores within this margin of it (the true partner was not detected as a corner,
  /// or the texture repeats). Negative = off: it costs one ZNCC per disparity of the range.
  float unique_margin = -1;
};

struct StereoMatch {
  int left = -1;             ///< index into the left Features
  int right = -1;            ///< index into the right Features
  float u_px = 0, v_px = 0;  ///< left pixel
  double disparity_px = 0;   ///< u_left - u_right, sub-pixel
  float zncc = 0;            ///< at the integer peak
};

/// Scratch buffers of `match_stereo` (kept by the caller so a loop does not allocate).
struct MatchScratch {
  std::vector<int> right_by_row, row_start;
  std::vector<int> left_by_row, left_row_start;
  std::vector<int> best_right, best_left;
};

/// The disparity near `d0` (sub-pixel) that best aligns the left patch at integer (u, v) with the
/// right image row v_right (a 1D Lucas-Kanade on zero-mean, unit-norm patches, linear
/// interpolation along the row); nullopt when it leaves the image, is flat or moves > 1 px.
std::optional<double> refine_disparity(const cv::Mat& left_grey, const cv::Mat& right_grey, int u,
                                       int v, int v_right, double d0, int radius, int iterations);

/// Appends the double-checked, sub-pixel matches between `left` and `right` to `out` (cleared
/// first). The images are those the features came from (for the sub-pixel search).
/// Preconditions: both Features have the same patch radius.
void match_stereo(const Features& left, const Features& right, const cv::Mat& left_grey,
                  const cv::Mat& right_grey, const MatchConfig& config, float min_patch_sigma,
                  MatchScratch& scratch, std::vector<StereoMatch>& out);

}  // namespace vireo::stereo
