// A tiny independent omni renderer for the attitude tests: paints each pixel from the world
// direction it sees (OmniCamera::lift; 2x2 subsamples per pixel near the horizon), with colours and
// textures that have nothing to do with vireo::render's. Sky above the true horizon, ground below.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <functional>

#include "camera/omni.h"
#include "geometry/frames.h"

namespace vireo::attitude::test {

/// Linear BGR (0..255) seen along a world direction (NED, unit).
using Painter = std::function<Eigen::Vector3d(const Eigen::Vector3d& world_dir)>;

/// Renders `cam` at attitude `world_R_camera`; pixels outside [inner_px, rim_px] of the centre
/// are black (the mirror's rim and centre). Adds Gaussian noise of `noise_sigma` grey levels.
cv::Mat paint_omni(const camera::OmniCamera& cam, const geometry::Mat3& world_R_camera,
                   const Painter& paint, double inner_px, double rim_px, double noise_sigma,
                   std::uint64_t seed);

/// The usable mask matching paint_omni's rim and centre, with `struts` dark radial bars masked.
cv::Mat ring_mask(const camera::OmniCamera& cam, double inner_px, double rim_px, int struts = 0);

/// Painters: `scheme` 0 = pale blue sky, green-brown ground with blotches; 1 = white-grey
/// overcast sky, dark brown ploughed ground with stripes. Both textured in azimuth so the
/// compass can lock on them; `hills_rad` raises the skyline by up to that much.
Painter scheme_painter(int scheme, double hills_rad = 0);

}  // namespace vireo::attitude::test
