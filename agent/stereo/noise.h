/// @file
/// The sensor noise of a grey frame, and the frame prepared for matching under it (issue 19).
/// Real cameras add read and shot noise (sigma ~6 per colour channel on stereo-survey-real, about
/// 4 in grey; 2 and 1.3 on the clean simulator frames). Then a 9x9 patch of flat ground varies
/// by the noise alone, passes a fixed texture threshold of 3 grey levels and correlates with
/// nothing; and two views of the same textured patch correlate at sigma_s^2 / (sigma_s^2 +
/// sigma_n^2), below the temporal threshold of 0.85 unless the texture is 2.4 times the noise.
/// So the frame's noise is measured each frame, the images are smoothed when it is high, and the
/// patch-texture threshold follows the noise that is left (docs/stereo.md, "Noise").
#pragma once

#include <opencv2/core/mat.hpp>

#include <vector>

namespace vireo::stereo {

/// Immerkaer's fast noise variance estimate (J. Immerkaer, "Fast Noise Variance Estimation",
/// CVIU 64(2), 1996): the image convolved with the difference of two Laplacians
///   N = [1 -2 1; -2 4 -2; 1 -2 1]
/// cancels smooth structure up to second order, and white noise of deviation sigma gives it a
/// deviation of 6 sigma (the kernel's squared weights sum to 36), so
///   sigma = sqrt(pi / 2) / (6 (W - 2)(H - 2)) * sum |I * N|.
/// Texture and edges leak in, so on a textured frame it is an upper bound: 1.5-2.1 grey levels on
/// the clean simulator frames, whose noise of 2 per BGR channel is 1.34 in grey. Grey CV_8UC1; 0
/// for images under 3x3. Every `row_step`-th interior row is used (1 = all).
double estimate_noise_sigma(const cv::Mat& grey, int row_step = 1);

/// The same estimate per block of `block` x `block` pixels, and the `quantile` (0..1) of the
/// blocks' values: texture and edges raise some blocks, noise raises all of them, so a low
/// quantile reads the noise on the flattest ground in view. On pure noise it reads low by the
/// blocks' spread (0.75 of sigma for 8 px blocks at the 0.05 quantile; NoiseConfig::block_bias).
/// `scratch` is reused between calls. 0 when no block fits.
double estimate_noise_sigma_blocks(const cv::Mat& grey, int block, double quantile,
                                   std::vector<double>& scratch);

struct NoiseConfig {
  /// Frames whose estimated noise is above this (grey levels of the grey image) are smoothed
  /// before corners and ZNCC; at or below it they are used as they are, so clean frames give the
  /// same figures as before issue 19. Measured (estimate_frame_noise, 30 s): clean stereo-survey
  /// 1.45-2.04 on seed 1 (sigma 2 per channel, x 0.67 by the grey conversion, plus texture), up
  /// to 2.9 and 3.7 on the more textured seeds 2 and 3; stereo-survey-real 3.2-5.5 on seeds 1-4
  /// (sigma 6 x 0.67 at grey 100).
  /// Negative: never smooth. Smoothing clean frames costs drift and yaw (docs/stereo.md, "Noise").
  double smooth_above_sigma = 3.0;
  /// The smallest binomial kernel (3 or 5) that brings the noise down to this (grey levels) is
  /// used, 5 when none does: 3x3 up to 5.3, 5x5 above (where 3x3 left the yaw at 1.6 deg).
  double max_residual_sigma = 2.0;
  /// 0: choose by max_residual_sigma; 3 or 5: always that kernel when smoothing.
  int smooth_kernel = 0;
  /// The patch-texture threshold is max(CornerConfig::min_patch_sigma, this x the noise left in
  /// the (smoothed) image). A flat patch of noise alone has a sample deviation close to the noise
  /// (81 samples), but the Harris maxima of a flat field are where the noise happens to be
  /// strongest, so the threshold sits well above it. 1.45 keeps the clean frames at the fixed 3
  /// grey levels (their noise reads at most 2.04 on seed 1). 0 = the fixed threshold only.
  double patch_sigma_per_noise = 1.45;
  /// The noise estimate: the `quantile` of estimate_noise_sigma_blocks over `block_px` blocks,
  /// divided by `block_bias`, what that quantile reads on white noise (measured 0.75 for 8 px and
  /// 0.05, for sigma 2 to 9; NoiseEstimate.BlocksReadTheNoiseOnTheFlattestGroundBesideTexture).
  /// Small blocks and a low quantile separate the clean frames from the real ones best.
  int block_px = 8;
  double quantile = 0.05;
  double block_bias = 0.75;
};

/// The frame's noise by the configured block estimate, bias-corrected (grey levels).
double estimate_frame_noise(const cv::Mat& grey, const NoiseConfig& config,
                            std::vector<double>& scratch);

/// The smoothing kernel side (0 = none, 3 or 5) for a frame of estimated noise `sigma`.
int smoothing_kernel_for(double sigma, const NoiseConfig& config);

/// Factor by which the smoothing of `kernel` (3 or 5, else 1 = none) scales white noise:
/// sqrt(sum of the 2D kernel's squared weights).
double smoothing_noise_factor(int kernel);

/// Smooths `grey` (CV_8UC1) in place with the binomial kernel of side `kernel` (3 or 5; others
/// leave it as it is); `scratch` is reused between calls.
void smooth_binomial(cv::Mat& grey, int kernel, cv::Mat& scratch);

}  // namespace vireo::stereo
