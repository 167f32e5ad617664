/// @file
/// A chart of one closed-loop run, like the paper's Figs. 16-19: the true pixel error (u, v),
/// the platform controllers' outputs and the heading controller's output over time, with the
/// frames not tracking and the heading engagement shaded. Drawn with OpenCV (no plotting
/// library on the build machines).
#pragma once

#include <opencv2/core/mat.hpp>

#include "closed_loop/harness.h"

namespace vireo::closed_loop {

/// A BGR image, width x (3 panels).
cv::Mat chart(const RunResult& r, int width_px = 1200, int panel_height_px = 220);

}  // namespace vireo::closed_loop
