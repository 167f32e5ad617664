/// @file
/// Internal: ray-casting of the targets (ground mark, van and its shadow) into a pinhole image.
#pragma once

#include "camera/pinhole.h"
#include "render/render_state.h"
#include "render/world_data.h"

#include <opencv2/core/mat.hpp>

namespace vireo::render::detail {

/// Draws state.targets over `bgr` (CV_8UC3, exposure applied, before blur and noise), with
/// quincunx supersampling (pixel centre and corners), inside each target's screen-space bounds
/// only. `rays` are the camera's pixel rays (row-major).
void draw_targets(cv::Mat& bgr, const camera::PinholeCamera& cam, const RaySet& rays,
                  const WorldData& w, const RenderState& state);

}  // namespace vireo::render::detail
