#include "render/sensor.h"

#include "render/world_data.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <vector>

namespace vireo::render::detail {

void apply_sensor(const cv::Mat& in, cv::Mat& out, const RenderState& state) {
  assert(in.type() == CV_8UC3);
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
  if (state.noise_sigma > 0) {
    assert(out.isContinuous());
    add_noise_fn()(out.data, out.total() * out.elemSize(), state.noise_seed, state.noise_sigma);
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
