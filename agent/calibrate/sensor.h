/// @file
/// Calibration results as the Kalibr/EuRoC sensor.yaml Vireo reads (design.md §3.2), written by
/// io's own writer (io::sensor_yaml) so that io::parse_sensor_yaml reads back exactly the model.
#pragma once

#include <string>

#include "base/result.h"
#include "camera/omni.h"
#include "camera/pinhole.h"
#include "geometry/frames.h"
#include "sensor/frame_source.h"

namespace vireo::calibrate {

/// What the calibration does not know: where the camera sits on the body and its frame rate.
struct SensorExtras {
  geometry::Pose body_T_sensor = geometry::Pose::Identity();  ///< T_BS
  double rate_hz = 0;  ///< 0 = not given: the file then has no rate_hz (see sensor_yaml_text)
  std::string comment;
};

sensor::CameraInfo omni_camera_info(const camera::OmniCamera& camera, const SensorExtras& extras);
sensor::CameraInfo pinhole_camera_info(const camera::PinholeCamera& camera,
                                       const SensorExtras& extras);

/// The sensor.yaml text. Without a rate the `rate_hz` line is left out rather than invented:
/// Vireo's dataset reader then asks for it ("rate_hz: missing"), so add it by hand.
std::string sensor_yaml_text(const sensor::CameraInfo& camera);

/// A pose from 16 comma-separated numbers (4x4 row-major, as T_BS in sensor.yaml) or 3 (a
/// translation in metres, no rotation). The error names the option.
base::Result<geometry::Pose, std::string> parse_pose(const std::string& text,
                                                     const std::string& option);

}  // namespace vireo::calibrate
