#include "stereo/noise.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <utility>

namespace vireo::stereo {

double estimate_noise_sigma(const cv::Mat& grey, int row_step) {
  const int w = grey.cols, h = grey.rows;
  if (w < 3 || h < 3 || grey.type() != CV_8UC1) return 0;
  row_step = std::max(1, row_step);
  std::int64_t sum = 0, n = 0;
  for (int v = 1; v < h - 1; v += row_step) {
    const unsigned char* up = grey.ptr<unsigned char>(v - 1);
    const unsigned char* row = grey.ptr<unsigned char>(v);
    const unsigned char* dn = grey.ptr<unsigned char>(v + 1);
    int acc = 0;  // at most 16 x 255 = 4080 per pixel, 318 pixels: fits an int per row
    for (int u = 1; u < w - 1; ++u) {
      const int corners = up[u - 1] + up[u + 1] + dn[u - 1] + dn[u + 1];
      const int edges = up[u] + dn[u] + row[u - 1] + row[u + 1];
      acc += std::abs(corners - 2 * edges + 4 * row[u]);
    }
    sum += acc;
    n += w - 2;
  }
  if (n == 0) return 0;
  constexpr double kPi = 3.14159265358979323846;
  return std::sqrt(kPi / 2) * static_cast<double>(sum) / (6.0 * static_cast<double>(n));
}

double estimate_noise_sigma_blocks(const cv::Mat& grey, int block, double quantile,
                                   std::vector<double>& scratch) {
  scratch.clear();
  const int w = grey.cols, h = grey.rows;
  if (grey.type() != CV_8UC1 || block < 1) return 0;
  // Blocks tile the interior (1 px in from the border, where the kernel fits).
  const int bw = (w - 2) / block, bh = (h - 2) / block;
  if (bw < 1 || bh < 1) return 0;
  for (int by = 0; by < bh; ++by)
    for (int bx = 0; bx < bw; ++bx) {
      std::int64_t sum = 0;
      for (int v = 1 + by * block; v < 1 + (by + 1) * block; ++v) {
        const unsigned char* up = grey.ptr<unsigned char>(v - 1);
        const unsigned char* row = grey.ptr<unsigned char>(v);
        const unsigned char* dn = grey.ptr<unsigned char>(v + 1);
        for (int u = 1 + bx * block; u < 1 + (bx + 1) * block; ++u) {
          const int corners = up[u - 1] + up[u + 1] + dn[u - 1] + dn[u + 1];
          const int edges = up[u] + dn[u] + row[u - 1] + row[u + 1];
          sum += std::abs(corners - 2 * edges + 4 * row[u]);
        }
      }
      scratch.push_back(static_cast<double>(sum));
    }
  const auto k = static_cast<std::size_t>(
      std::clamp(quantile, 0.0, 1.0) * static_cast<double>(scratch.size() - 1) + 0.5);
  std::nth_element(scratch.begin(), scratch.begin() + k, scratch.end());
  constexpr double kPi = 3.14159265358979323846;
  return std::sqrt(kPi / 2) * scratch[k] / (6.0 * block * block);
}

double smoothing_noise_factor(int kernel) {
  // 1D weights' squared sums: [1 2 1]/4 -> 6/16, [1 4 6 4 1]/16 -> 70/256; 2D is the square.
  if (kernel == 3) return 6.0 / 16.0;
  if (kernel == 5) return 70.0 / 256.0;
  return 1.0;
}

double estimate_frame_noise(const cv::Mat& grey, const NoiseConfig& c,
                            std::vector<double>& scratch) {
  const double raw = estimate_noise_sigma_blocks(grey, c.block_px, c.quantile, scratch);
  return c.block_bias > 0 ? raw / c.block_bias : raw;
}

int smoothing_kernel_for(double sigma, const NoiseConfig& c) {
  if (c.smooth_above_sigma < 0 || !(sigma > c.smooth_above_sigma)) return 0;
  if (c.smooth_kernel == 3 || c.smooth_kernel == 5) return c.smooth_kernel;
  return sigma * smoothing_noise_factor(3) <= c.max_residual_sigma ? 3 : 5;
}

void smooth_binomial(cv::Mat& grey, int kernel, cv::Mat& scratch) {
  if (kernel != 3 && kernel != 5) return;
  // sigma 0 gives OpenCV's fixed binomial kernels for sizes 3 and 5 (integer arithmetic on 8U).
  cv::GaussianBlur(grey, scratch, cv::Size(kernel, kernel), 0, 0, cv::BORDER_REPLICATE);
  std::swap(grey, scratch);
}

}  // namespace vireo::stereo
