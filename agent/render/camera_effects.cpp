#include "render/camera_effects.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <vector>

namespace vireo::render {

double vignetting_gain(const Vignetting& v, double cos_theta, double rho) {
  switch (v.model) {
    case Vignetting::Model::none:
      return 1;
    case Vignetting::Model::cos4: {
      const double c2 = cos_theta * cos_theta;
      return 1 - v.strength * (1 - c2 * c2);
    }
    case Vignetting::Model::polynomial: {
      const double r2 = rho * rho;
      return 1 + v.k2 * r2 + v.k4 * r2 * r2;
    }
  }
  return 1;
}

namespace {

template <typename CosTheta>
cv::Mat make_map(int w, int h, double cu, double cv, const Vignetting& v, CosTheta cos_theta) {
  if (v.model == Vignetting::Model::none) return {};
  cv::Mat map(h, w, CV_32FC1);
  // Normalised by the distance from the principal point to the farthest corner.
  const double du = std::max(cu, w - 1 - cu), dv = std::max(cv, h - 1 - cv);
  const double r_max = std::max(1.0, std::hypot(du, dv));
  for (int y = 0; y < h; ++y) {
    float* row = map.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const double rho = std::hypot(x - cu, y - cv) / r_max;
      const double g = vignetting_gain(v, cos_theta(x, y), rho);
      row[x] = static_cast<float>(std::clamp(g, 0.0, 4.0));
    }
  }
  return map;
}

}  // namespace

cv::Mat vignetting_map(const camera::PinholeCamera& c, const Vignetting& v) {
  return make_map(c.width, c.height, c.cu, c.cv, v, [&](int x, int y) {
    return c.ray({static_cast<double>(x), static_cast<double>(y)}).z();
  });
}

cv::Mat vignetting_map(const camera::OmniCamera& c, const Vignetting& v) {
  assert(v.model != Vignetting::Model::cos4);
  return make_map(c.width, c.height, c.cu, c.cv, v, [](int, int) { return 1.0; });
}

void add_shot_and_read_noise(cv::Mat& image, std::uint64_t seed, double read_sigma,
                             double shot_gain) {
  assert(image.depth() == CV_8U && image.isContinuous());
  // Irwin-Hall: the sum of a xorshift32 output's four bytes has mean 510 and sd 147.80; scaled to
  // sigma(I) in Q15 by a table over the byte's value I, all in integers (as the kernels' noise).
  std::array<std::int32_t, 256> k{};
  for (int i = 0; i < 256; ++i) {
    const double sigma = std::sqrt(read_sigma * read_sigma + shot_gain * i);
    k[static_cast<std::size_t>(i)] =
        static_cast<std::int32_t>(std::min(sigma / 147.80 * 32768.0 + 0.5, 32767.0 * 4));
  }
  const std::uint32_t key_a = static_cast<std::uint32_t>(seed) ^ 0x510E527Fu;
  const std::uint32_t key_b = static_cast<std::uint32_t>(seed >> 32) * 0x9B05688Cu + 0x1F83D9ABu;
  std::array<std::uint32_t, 32> st{};
  for (std::uint32_t j = 0; j < 32; ++j) {
    std::uint32_t h = (j * 0x9E3779B1u) ^ (key_b * 0x85EBCA77u) ^ key_a;
    h ^= h >> 15;
    h *= 0x2C1B3C6Du;
    h ^= h >> 12;
    h *= 0x297A2D39u;
    h ^= h >> 15;
    st[j] = h | 1u;
  }
  std::uint8_t* data = image.data;
  const std::size_t n = image.total() * image.elemSize();
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t& x = st[i & 31];
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    const std::int32_t sum =
        static_cast<std::int32_t>((x & 255) + ((x >> 8) & 255) + ((x >> 16) & 255) + (x >> 24)) -
        510;
    const std::int32_t v = data[i] + ((sum * k[data[i]] + 16384) >> 15);
    data[i] = static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
  }
}

namespace {

// ITU T.81 Annex K tables (luminance, chrominance), in natural (row-major) order.
constexpr std::array<int, 64> kLuma = {
    16, 11, 10, 16, 24,  40,  51,  61,  12, 12, 14, 19, 26,  58,  60,  55,
    14, 13, 16, 24, 40,  57,  69,  56,  14, 17, 22, 29, 51,  87,  80,  62,
    18, 22, 37, 56, 68,  109, 103, 77,  24, 35, 55, 64, 81,  104, 113, 92,
    49, 64, 78, 87, 103, 121, 120, 101, 72, 92, 95, 98, 112, 100, 103, 99};
constexpr std::array<int, 64> kChroma = {
    17, 18, 24, 47, 99, 99, 99, 99, 18, 21, 26, 66, 99, 99, 99, 99, 24, 26, 56, 99, 99, 99,
    99, 99, 47, 66, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99,
    99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99};

std::array<double, 64> scaled_table(const std::array<int, 64>& base, int quality) {
  const int s = quality < 50 ? 5000 / quality : 200 - 2 * quality;
  std::array<double, 64> q{};
  for (std::size_t i = 0; i < 64; ++i) q[i] = std::clamp((base[i] * s + 50) / 100, 1, 255);
  return q;
}

/// Round to nearest, ties to even (as std::nearbyint in the default mode), without a libm call:
/// adding and removing 1.5 * 2^52 leaves the integer part (|x| < 2^51; exact IEEE arithmetic).
inline double round_even(double x) {
  constexpr double k = 6755399441055744.0;
  return (x + k) - k;
}

struct Dct {
  double c[8][8];  ///< c[k][n] = a(k) cos((2n + 1) k pi / 16), orthonormal
  Dct() {
    for (int k = 0; k < 8; ++k) {
      const double a = k == 0 ? std::sqrt(0.125) : 0.5;
      for (int n = 0; n < 8; ++n) c[k][n] = a * std::cos((2 * n + 1) * k * M_PI / 16);
    }
  }
};

/// One plane (w x h, a multiple of 8 each) through DCT, quantisation and back, in place.
void code_plane(std::vector<double>& p, int w, int h, const std::array<double, 64>& q) {
  static const Dct dct;
  double blk[8][8], tmp[8][8];
  for (int by = 0; by < h; by += 8) {
    for (int bx = 0; bx < w; bx += 8) {
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) blk[y][x] = p[(by + y) * w + bx + x] - 128;
      for (int y = 0; y < 8; ++y)  // rows
        for (int k = 0; k < 8; ++k) {
          double s = 0;
          for (int n = 0; n < 8; ++n) s += dct.c[k][n] * blk[y][n];
          tmp[y][k] = s;
        }
      for (int k = 0; k < 8; ++k)  // columns, then quantise and dequantise
        for (int x = 0; x < 8; ++x) {
          double s = 0;
          for (int n = 0; n < 8; ++n) s += dct.c[k][n] * tmp[n][x];
          const double qq = q[static_cast<std::size_t>(k * 8 + x)];
          blk[k][x] = round_even(s / qq) * qq;
        }
      for (int y = 0; y < 8; ++y)  // inverse: columns
        for (int x = 0; x < 8; ++x) {
          double s = 0;
          for (int k = 0; k < 8; ++k) s += dct.c[k][y] * blk[k][x];
          tmp[y][x] = s;
        }
      for (int y = 0; y < 8; ++y)  // rows; samples are 8-bit again
        for (int x = 0; x < 8; ++x) {
          double s = 0;
          for (int k = 0; k < 8; ++k) s += dct.c[k][x] * tmp[y][k];
          p[(by + y) * w + bx + x] = std::clamp(round_even(s + 128), 0.0, 255.0);
        }
    }
  }
}

}  // namespace

void jpeg_round_trip(const cv::Mat& bgr, cv::Mat& out, int quality) {
  assert(bgr.type() == CV_8UC3 && quality >= 1 && quality <= 100);
  const int w = bgr.cols, h = bgr.rows;
  const int W = (w + 15) / 16 * 16, H = (h + 15) / 16 * 16;  // whole 4:2:0 MCUs
  const int cw = W / 2, ch = H / 2;
  // Per-thread planes, grown and never shrunk: no allocation (and no page faults) per frame.
  thread_local std::vector<double> Y, Cb, Cr, sb, sr;
  Y.resize(static_cast<std::size_t>(W) * H);
  Cb.resize(Y.size());
  Cr.resize(Y.size());
  for (int y = 0; y < H; ++y) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(std::min(y, h - 1));
    for (int x = 0; x < W; ++x) {
      const cv::Vec3b p = row[std::min(x, w - 1)];  // edge replication, as libjpeg pads
      const double b = p[0], g = p[1], r = p[2];
      const std::size_t i = static_cast<std::size_t>(y) * W + x;
      Y[i] = 0.299 * r + 0.587 * g + 0.114 * b;
      Cb[i] = -0.168736 * r - 0.331264 * g + 0.5 * b + 128;
      Cr[i] = 0.5 * r - 0.418688 * g - 0.081312 * b + 128;
    }
  }
  sb.resize(static_cast<std::size_t>(cw) * ch);
  sr.resize(sb.size());
  for (int y = 0; y < ch; ++y)
    for (int x = 0; x < cw; ++x) {
      const std::size_t a = static_cast<std::size_t>(2 * y) * W + 2 * x;
      sb[y * cw + x] = round_even((Cb[a] + Cb[a + 1] + Cb[a + W] + Cb[a + W + 1]) / 4);
      sr[y * cw + x] = round_even((Cr[a] + Cr[a + 1] + Cr[a + W] + Cr[a + W + 1]) / 4);
    }
  for (double& v : Y) v = round_even(v);
  code_plane(Y, W, H, scaled_table(kLuma, quality));
  const auto qc = scaled_table(kChroma, quality);
  code_plane(sb, cw, ch, qc);
  code_plane(sr, cw, ch, qc);
  // Triangle ("fancy") upsampling: 3/4 of the nearest chroma sample, 1/4 of the next, each axis.
  const auto up = [&](const std::vector<double>& s, int x, int y) {
    const int x0 = x / 2, y0 = y / 2;
    const int x1 = std::clamp(x % 2 ? x0 + 1 : x0 - 1, 0, cw - 1);
    const int y1 = std::clamp(y % 2 ? y0 + 1 : y0 - 1, 0, ch - 1);
    return (9 * s[y0 * cw + x0] + 3 * s[y0 * cw + x1] + 3 * s[y1 * cw + x0] + s[y1 * cw + x1]) / 16;
  };
  out.create(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y) {
    cv::Vec3b* row = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < w; ++x) {
      const double yy = Y[static_cast<std::size_t>(y) * W + x];
      const double cb = up(sb, x, y) - 128, cr = up(sr, x, y) - 128;
      const auto px = [](double v) {
        return static_cast<std::uint8_t>(std::clamp(round_even(v), 0.0, 255.0));
      };
      row[x] = {px(yy + 1.772 * cb), px(yy - 0.344136 * cb - 0.714136 * cr), px(yy + 1.402 * cr)};
    }
  }
}

}  // namespace vireo::render
