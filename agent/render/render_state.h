/// @file
/// What changes from frame to frame: where the camera is, the targets, and the sensor settings.
#pragma once

#include "geometry/frames.h"

#include <cstdint>
#include <vector>

namespace vireo::render {

/// An object on the ground that the pinhole renderer ray-casts (the omni renderer ignores them:
/// at its resolution they are a few pixels).
struct Target {
  enum class Kind {
    ground_mark,  ///< a flat 1.2 m square pad with a white cross (1 m arms) on the ground
    van,          ///< a 5 x 2 x 2 m box van: white body, dark windows, wheels, roof pattern
  };
  Kind kind = Kind::ground_mark;
  Eigen::Vector3d world_p_m = Eigen::Vector3d::Zero();  ///< centre of its footprint on the ground
  double yaw_rad = 0;  ///< heading of the target's x axis (van: forward), from north towards east
};

struct RenderState {
  /// The camera's pose in the world (NED): maps camera-frame points to world points. The camera
  /// must be above the ground: world_T_camera.translation().z() < 0.
  geometry::Pose world_T_camera = geometry::Pose::Identity();
  std::vector<Target> targets;
  double exposure = 1.0;         ///< multiplies the radiance before the 8-bit clip
  std::uint64_t noise_seed = 0;  ///< sensor noise is a pure function of this seed and the pixel
  double noise_sigma = 2.0;      ///< grey levels (per channel), 0..147; 0 = no noise
  double blur_sigma_px = 0.5;    ///< optics blur (Gaussian); 0 = none
};

}  // namespace vireo::render
