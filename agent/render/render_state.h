/// @file
/// What changes from frame to frame: where the camera is, the targets, and the sensor settings.
#pragma once

#include "geometry/frames.h"

#include <opencv2/core/mat.hpp>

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

  // Camera effects (render/camera_effects.h); the defaults leave the image as above.
  /// Motion blur: the camera's poses at the middles of N equal slices of the exposure. With two
  /// or more the frame is the mean of the N renders (targets drawn in each), then the sensor
  /// effects below; fewer: a still frame from world_T_camera.
  std::vector<geometry::Pose> exposure_world_T_camera;
  /// Per-pixel vignetting gain (CV_32FC1 of the image's size, render::vignetting_map); empty =
  /// none. Applied to the clipped 8-bit image, before the optics blur.
  cv::Mat vignetting;
  /// Shot noise: variance shot_noise_gain * I (grey levels^2, I the pixel's grey level) on top of
  /// noise_sigma^2; 0 = the signal-independent noise_sigma alone.
  double shot_noise_gain = 0;
  double offset = 0;     ///< black level added after the noise, grey levels (-64..64)
  int jpeg_quality = 0;  ///< 1..100: a JPEG-like round trip last; 0 = none
};

}  // namespace vireo::render
