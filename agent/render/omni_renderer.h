/// @file
/// Renders the omnidirectional (catadioptric) camera: every pixel's ray on the unit sphere is
/// lifted once (closed form of the unified model), then each frame rotates the rays into the world
/// and shades them (ground with texture and haze below the horizon, sky, clouds, sun and hills
/// above it). The mirror rim, the camera's reflection at the centre and the vehicle's struts are
/// drawn as real mirror images show them and left out of `mask()`.
///
/// Thread safety: `render` is const and may run concurrently on the same renderer.
#pragma once

#include "camera/omni.h"
#include "render/render_state.h"
#include "render/world.h"

#include <opencv2/core/mat.hpp>

#include <memory>
#include <vector>

namespace vireo::render {

/// What of the vehicle and the mirror the omni image shows.
struct OmniRig {
  double rim_radius_px = 235;    ///< beyond: the mirror's rim (black); around (cu, cv)
  double centre_radius_px = 40;  ///< within: the camera's own reflection (black)
  /// Azimuths of the vehicle's struts in the omni camera frame (atan2(y, x) about its z axis, i.e.
  /// body azimuth for a level mount): dark radial bars across the ring.
  std::vector<double> strut_azimuths_rad = {0.7854, 2.3562, -2.3562, -0.7854};
  double strut_half_width_rad = 0.035;
};

class OmniRenderer {
 public:
  /// Lifts every pixel once. Preconditions: camera.width, height > 0; rig radii >= 0.
  OmniRenderer(const camera::OmniCamera& camera, const World& world, OmniRig rig = {});
  ~OmniRenderer();
  OmniRenderer(OmniRenderer&&) noexcept;
  OmniRenderer& operator=(OmniRenderer&&) noexcept;

  /// A CV_8UC3 BGR image of camera.height x camera.width: the world seen from
  /// state.world_T_camera; rim and centre black, struts dark. Deterministic: the same state gives
  /// the same bytes. `state.targets` are ignored.
  cv::Mat render(const RenderState& state) const;
  /// The same, into `out` (reallocated only when its size or type differs).
  void render(const RenderState& state, cv::Mat& out) const;

  /// CV_8UC1, 255 where the pixel sees the world (inside the ring, off the struts), 0 elsewhere.
  const cv::Mat& mask() const;

  const camera::OmniCamera& camera() const;
  const OmniRig& rig() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vireo::render
