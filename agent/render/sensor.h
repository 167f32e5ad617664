/// @file
/// Internal: the sensor effects shared by the renderers (optics blur, noise).
#pragma once

#include "render/render_state.h"

#include <opencv2/core/mat.hpp>

namespace vireo::render::detail {

/// out = `in` times state.vignetting, Gaussian blur (state.blur_sigma_px; a copy when 0), plus
/// noise (state.noise_sigma, state.shot_noise_gain, state.noise_seed), plus state.offset, then
/// state.jpeg_quality's round trip. `in` is a CV_8UC3 image; `out` is (re)allocated to its
/// size only when needed. Deterministic.
void apply_sensor(const cv::Mat& in, cv::Mat& out, const RenderState& state);

/// Motion blur: accumulates `frame` (CV_8UC3), the `index`-th of `count` sub-frames, into `sum`
/// (a per-thread CV_16UC3 scratch); after the last one `frame` holds the rounded mean.
void average_into(cv::Mat& sum, const cv::Mat& frame, int index, int count);

/// A per-thread scratch image of the given size and type (contents undefined), valid until the
/// next call with the same slot on this thread.
cv::Mat scratch_image(int slot, int rows, int cols, int type);

}  // namespace vireo::render::detail
