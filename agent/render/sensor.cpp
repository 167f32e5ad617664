#include "render/sensor.h"

#include "render/camera_effects.h"
#include "render/world_data.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <vector>

namespace vireo::render::detail {

namespace {

void apply_vignetting(cv::Mat& img, const cv::Mat& gain) {
  assert(gain.type() == CV_32FC1 && gain.rows == img.rows && gain.cols == img.cols);
  for (int y = 0; y < img.rows; ++y) {
    std::uint8_t* p = img.ptr<std::uint8_t>(y);
    const float* g = gain.ptr<float>(y);
    for (int x = 0; x < img.cols; ++x) {
      for (int c = 0; c < 3; ++c) {
        const float v = static_cast<float>(p[3 * x + c]) * g[x] + 0.5f;
        p[3 * x + c] = static_cast<std::uint8_t>(std::min(v, 255.0f));
      }
    }
  }
}

void apply_offset(cv::Mat& img, double offset) {
  const int k = static_cast<int>(std::lround(offset));
  std::uint8_t* p = img.data;
  const std::size_t n = img.total() * img.elemSize();
  for (std::size_t i = 0; i < n; ++i)
    p[i] = static_cast<std::uint8_t>(std::clamp(p[i] + k, 0, 255));
}

}  // namespace

void average_into(cv::Mat& sum, const cv::Mat& frame, int index, int count) {
  assert(frame.type() == CV_8UC3 && frame.isContinuous());
  const std::size_t n = frame.total() * 3;
  if (index == 0) sum = scratch_image(3, frame.rows, frame.cols, CV_16UC3);
  std::uint16_t* s = sum.ptr<std::uint16_t>();
  const std::uint8_t* f = frame.data;
  if (index == 0) {
    for (std::size_t i = 0; i < n; ++i) s[i] = f[i];
  } else {
    for (std::size_t i = 0; i < n; ++i) s[i] = static_cast<std::uint16_t>(s[i] + f[i]);
  }
  if (index == count - 1) {
    // The mean, rounded, back into `frame`.
    std::uint8_t* out = const_cast<cv::Mat&>(frame).data;
    const unsigned half = static_cast<unsigned>(count) / 2;
    for (std::size_t i = 0; i < n; ++i)
      out[i] = static_cast<std::uint8_t>((s[i] + half) / static_cast<unsigned>(count));
  }
}

void apply_sensor(const cv::Mat& in_raw, cv::Mat& out, const RenderState& state) {
  assert(in_raw.type() == CV_8UC3);
  cv::Mat in = in_raw;
  if (!state.vignetting.empty()) {
    in = scratch_image(2, in_raw.rows, in_raw.cols, CV_8UC3);
    in_raw.copyTo(in);
    apply_vignetting(in, state.vignetting);
  }
  out.create(in.rows, in.cols, CV_8UC3);
  const double sigma = state.blur_sigma_px;
  if (sigma > 0 && sigma <= 0.6 && in.isContinuous() && out.isContinuous()) {
    // A 3-tap kernel is exact to < 0.5 % here (the next tap would weigh exp(-2 / sigma^2)).
    const double w1 = std::exp(-0.5 / (sigma * sigma));
    const int k1 = static_cast<int>(std::lround(256 * w1 / (1 + 2 * w1)));
    thread_local std::vector<std::uint8_t> scratch;
    scratch.resize(static_cast<std::size_t>(3 * in.cols + 6));
    blur3_fn()(in.data, out.data, in.cols, in.rows, 256 - 2 * k1, k1, scratch.data());
  } else if (sigma > 0) {
    const int half = std::max(1, static_cast<int>(std::lround(2.5 * state.blur_sigma_px)));
    cv::GaussianBlur(in, out, cv::Size(2 * half + 1, 2 * half + 1), state.blur_sigma_px,
                     state.blur_sigma_px, cv::BORDER_REFLECT_101);
  } else {
    in.copyTo(out);
  }
  if (state.shot_noise_gain > 0) {
    add_shot_and_read_noise(out, state.noise_seed, state.noise_sigma, state.shot_noise_gain);
  } else if (state.noise_sigma > 0) {
    assert(out.isContinuous());
    add_noise_fn()(out.data, out.total() * out.elemSize(), state.noise_seed, state.noise_sigma);
  }
  if (state.offset != 0) apply_offset(out, state.offset);
  if (state.jpeg_quality > 0) {
    cv::Mat coded = scratch_image(2, out.rows, out.cols, CV_8UC3);
    jpeg_round_trip(out, coded, state.jpeg_quality);
    coded.copyTo(out);
  }
}

cv::Mat scratch_image(int slot, int rows, int cols, int type) {
  // Grown, never shrunk: a thread that renders several cameras in turn does not reallocate.
  thread_local std::array<std::vector<std::uint8_t>, 4> buffers;
  std::vector<std::uint8_t>& b = buffers.at(static_cast<std::size_t>(slot));
  const std::size_t bytes = static_cast<std::size_t>(rows) * cols * CV_ELEM_SIZE(type);
  if (b.size() < bytes) b.resize(bytes);
  return cv::Mat(rows, cols, type, b.data());
}

}  // namespace vireo::render::detail
