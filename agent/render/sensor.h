/// @file
/// Internal: the sensor effects shared by the renderers (optics blur, noise).
#pragma once

#include "render/render_state.h"

#include <opencv2/core/mat.hpp>

namespace vireo::render::detail {

/// out = Gaussian blur of `in` (state.blur_sigma_px; a copy when 0) plus additive noise
/// (state.noise_sigma, state.noise_seed). `in` is a CV_8UC3 image; `out` is (re)allocated to its
/// size only when needed. Deterministic.
void apply_sensor(const cv::Mat& in, cv::Mat& out, const RenderState& state);

/// A per-thread scratch image of the given size and type (contents undefined), valid until the
/// next call with the same slot on this thread.
cv::Mat scratch_image(int slot, int rows, int cols, int type);

}  // namespace vireo::render::detail
