/// @file
/// Renders a pinhole camera (the down-looking stereo pair, the pan-tilt tracking camera): each
/// pixel's ray is computed once (distortion included), then each frame rotates the rays into the
/// world and shades them like the omni renderer; the targets (ground mark, van) are ray-cast on top
/// with 2x2 supersampling.
///
/// Thread safety: `render` is const and may run concurrently on the same renderer.
#pragma once

#include "camera/pinhole.h"
#include "render/render_state.h"
#include "render/world.h"

#include <opencv2/core/mat.hpp>

#include <memory>

namespace vireo::render {

class PinholeRenderer {
 public:
  /// Precomputes the pixel rays. Preconditions: camera.width, height > 0, fu, fv > 0.
  PinholeRenderer(const camera::PinholeCamera& camera, const World& world);
  ~PinholeRenderer();
  PinholeRenderer(PinholeRenderer&&) noexcept;
  PinholeRenderer& operator=(PinholeRenderer&&) noexcept;

  /// A CV_8UC3 BGR image of camera.height x camera.width seen from state.world_T_camera (camera
  /// frame OpenCV style: z forward, x right, y down). Deterministic for a given state.
  cv::Mat render(const RenderState& state) const;
  /// The same, into `out` (reallocated only when its size or type differs).
  void render(const RenderState& state, cv::Mat& out) const;

  const camera::PinholeCamera& camera() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vireo::render
