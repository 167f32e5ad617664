/// @file
/// Zero-mean normalised cross-correlation (ZNCC) of square grey patches, and the sub-pixel peak
/// of a sampled correlation curve. A patch is stored zero-mean and unit-norm once, so the ZNCC of
/// two stored patches is their dot product (1 = identical up to gain and offset, -1 = inverted).
#pragma once

#include <opencv2/core/mat.hpp>

#include <optional>
#include <utility>
#include <vector>

namespace vireo::stereo {

/// Number of samples of a patch of radius r: (2r + 1)^2.
inline int patch_size(int radius) {
  return (2 * radius + 1) * (2 * radius + 1);
}

/// Writes the zero-mean, unit-norm patch of `grey` (CV_8UC1) centred at pixel (u, v) into `out`
/// (patch_size(radius) floats). False when the patch leaves the image or its standard deviation
/// is below `min_sigma` grey levels (flat, textureless: its ZNCC would be noise).
bool normalized_patch(const cv::Mat& grey, int u, int v, int radius, float min_sigma, float* out);

/// ZNCC of two stored patches of n samples.
float zncc(const float* a, const float* b, int n);

/// ZNCC of the stored patch `a` against the image patch centred at (u, v); nullopt when that
/// patch leaves the image or is flatter than `min_sigma`.
std::optional<float> zncc_at(const float* a, const cv::Mat& grey, int u, int v, int radius,
                             float min_sigma);

/// The offset in (-1, 1) of the maximum of the parabola through (-1, left), (0, centre),
/// (1, right); nullopt unless centre is a strict local maximum (the curve is not peaked there).
std::optional<double> parabola_peak(double left, double centre, double right);

/// Corners with their stored patches.
struct Features {
  int radius = 4;
  std::vector<cv::Point2f> px;       ///< corner pixels (integer positions from the detector)
  std::vector<float> patches;        ///< px.size() * patch_size(radius), row-major per patch
  std::vector<unsigned char> valid;  ///< 1 when the patch exists (inside, textured)

  const float* patch(std::size_t i) const { return patches.data() + i * patch_size(radius); }
  std::size_t size() const { return px.size(); }
};

struct CornerConfig {
  /// 700 in 5-px cells: low over sparse grass, 300 in 8-px cells left too few on the texture
  /// (issue 13, docs/stereo.md); OdometryConfig::sparse_corners() has the old settings.
  int max_corners = 700;
  int cell_px = 5;  ///< at most one corner per cell of this size (spreads them over the image)
  double quality_level = 0.001;  ///< of the strongest Harris response (low: dim grass
                                 ///< beside a bright road must still give corners)
  /// The threshold is at most this times the median of the cells' strongest responses (0 = no
  /// cap), so that one bright mark in view does not lift it over a sparse field's corners.
  double median_cap = 1;
  double harris_k = 0.04;
  int patch_radius = 4;          ///< 9x9 ZNCC patches; at most 20
  float min_patch_sigma = 3.0f;  ///< grey levels; flatter patches are not matched
};

struct CornerScratch {
  cv::Mat harris;               ///< CV_32F response
  std::vector<int> xx, yy, xy;  ///< gradient products, then their 3-row sums
  std::vector<std::pair<float, int>> cells;
  std::vector<float> cell_max;
};

/// The Harris response det(M) - k trace(M)^2 of the 3x3-summed structure tensor M of central
/// differences (integer arithmetic until the response); 0 within 2 px of the border. The tensor of
/// cv::cornerHarris(grey, out, 3, 1, k) up to a scale, without its border extrapolation.
void harris_response(const cv::Mat& grey, double k, CornerScratch& scratch);

/// Harris corners and their patches: harris_response; in each cell the strongest pixel, kept
/// when it is a 3x3 local maximum above quality_level times the strongest response; the best
/// max_corners of those. `out` and `scratch` are reused between calls.
void detect_features(const cv::Mat& grey, const CornerConfig& config, Features& out,
                     CornerScratch& scratch);

}  // namespace vireo::stereo
