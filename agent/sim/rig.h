/// @file
/// The vehicle's cameras: models, rates, and where they sit on the body (body_T_sensor, T_BS in
/// the dataset's sensor.yaml).
///
/// - cam_omni: catadioptric, unified model, mirror axis = body z (the paper's set-up: mirror facing
///   down, camera looking up at it, frame = body FRD), 0.30 m below the body origin.
/// - cam_left, cam_right: down-looking stereo pair, 320x240. Optical axis = body z (down), image
///   x = body y (right), image y = -body x (the top of the image is forward); the pair straddles
///   the body x axis, baseline along body y (right camera at +baseline/2).
/// - cam_track: 640x480 on the pan-tilt platform; its T_BS is the pose at pan = tilt = 0 and its
///   real pose at each instant follows pantilt0 (see PanTiltParams).
#pragma once

#include <string>
#include <vector>

#include "camera/omni.h"
#include "camera/pinhole.h"
#include "geometry/frames.h"
#include "render/omni_renderer.h"
#include "sim/camera_effects.h"
#include "sim/sensors.h"

namespace vireo::sim {

enum class CameraModel { pinhole, omni };

struct CameraSpec {
  std::string name;
  CameraModel model = CameraModel::pinhole;
  camera::PinholeCamera pinhole;  ///< when model == pinhole
  camera::OmniCamera omni;        ///< when model == omni
  render::OmniRig omni_rig;       ///< when model == omni: rim, centre, struts
  /// When model == omni: how sensor.yaml describes the camera (the images are the same).
  /// false: Vireo's (fv < 0, right-handed frame); true: OpenCV's/Kalibr's (fv > 0, p1 negated,
  /// the y-flipped frame, same T_BS): camera::OmniCamera::other_handedness().
  bool omni_opencv_convention = false;
  double rate_hz = 15;
  geometry::Pose body_T_sensor = geometry::Pose::Identity();
  bool on_pantilt = false;  ///< body_T_sensor then holds at pan = tilt = 0 only
  bool enabled = true;
  double noise_sigma = 2.0;  ///< grey levels
  double blur_sigma_px = 0.5;
  double exposure_variation = 0.04;  ///< auto-exposure wander (sigma of the gain)
  double exposure_tau_s = 2.0;
  double drop_probability = 0;  ///< chance that a frame is lost
  CameraEffects effects;        ///< real-camera effects, all off by default

  int width() const { return model == CameraModel::omni ? omni.width : pinhole.width; }
  int height() const { return model == CameraModel::omni ? omni.height : pinhole.height; }
};

struct RigParams {
  double stereo_baseline_m = 0.10;
  geometry::Vec3 stereo_centre_body_m{0.05, 0.0, 0.20};
  geometry::Vec3 omni_body_m{0.0, 0.0, 0.30};
};

/// body_R_sensor of a down-looking camera (see the file comment).
geometry::Mat3 down_looking_R();

/// The default rig: cam_omni (paper's hyperbolic mirror, 640x480 @ 15 Hz), cam_left and cam_right
/// (320x240 @ 15 Hz), cam_track (640x480 @ 30 Hz) on the pan-tilt platform.
std::vector<CameraSpec> default_rig(const RigParams& rig, const PanTiltParams& pantilt);

}  // namespace vireo::sim
