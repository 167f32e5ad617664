/// @file
/// A camera's description as a Kalibr/EuRoC sensor.yaml states it (design.md §3.2): model,
/// intrinsics, distortion, T_BS, the omni mask and Vireo's pan-tilt mount. Every source (the
/// simulator, a dataset, a camera) describes its cameras with it; the vision cores read it.
/// Plain data, no I/O: the sensor.yaml reader and writer are in io/.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "camera/omni.h"
#include "camera/pinhole.h"
#include "geometry/frames.h"

namespace vireo::sensor {

/// Vireo's extension of a camera's sensor.yaml for a camera on the pan-tilt platform:
///   body_T_camera(pan, tilt) = body_T_platform * Rz(pan) * Ry(-tilt) * platform_T_camera,
/// with the platform frame body-aligned (FRD) and the angles from pantilt0/data.csv.
///
/// The servos' command scale: counts 0..kMaxCmd span each range linearly, count 0 at the
/// minimum (pan: left, tilt: up) and kMaxCmd at the maximum (docs/datasets.md, `pantilt:`).
struct PanTiltMount {
  static constexpr double kMaxCmd = 255;
  geometry::Pose body_T_platform = geometry::Pose::Identity();
  geometry::Pose platform_T_camera = geometry::Pose::Identity();
  double pan_min_rad = 0, pan_max_rad = 0;
  double tilt_min_rad = 0, tilt_max_rad = 0;

  geometry::Pose body_T_camera(double pan_rad, double tilt_rad) const;
  double pan_rad_per_cmd() const { return (pan_max_rad - pan_min_rad) / kMaxCmd; }
  double tilt_rad_per_cmd() const { return (tilt_max_rad - tilt_min_rad) / kMaxCmd; }
};

/// A camera's calibration, as a Kalibr/EuRoC sensor.yaml states it (design.md §3.2).
struct CameraInfo {
  enum class Model { pinhole, omni };
  std::string name;  ///< the dataset folder name: cam_omni, cam_left, cam0, ...
  Model model = Model::pinhole;
  int width = 0, height = 0;
  double rate_hz = 0;
  geometry::Pose body_T_sensor = geometry::Pose::Identity();  ///< T_BS
  std::vector<double> intrinsics;  ///< pinhole: fu fv cu cv; omni: xi fu fv cu cv
  std::string distortion_model = "radial-tangential";
  std::vector<double> distortion_coefficients{0, 0, 0, 0};  ///< k1 k2 p1 p2
  std::string comment;
  cv::Mat mask;  ///< omni: CV_8UC1, non-zero = usable pixel; empty = all usable
  std::optional<PanTiltMount> pantilt;

  /// Preconditions: model == pinhole (resp. omni) and intrinsics of the right size.
  camera::PinholeCamera pinhole() const;
  camera::OmniCamera omni() const;
};

/// Index of the camera called `name`, or -1.
int camera_index(const std::vector<CameraInfo>& cameras, const std::string& name);

}  // namespace vireo::sensor
