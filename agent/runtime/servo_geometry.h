/// @file
/// The servoing's platform geometry from the tracking camera's own calibration, not the
/// simulator's: every geometric field of control::ServoConfig comes from the camera's
/// sensor::CameraInfo (its sensor.yaml, or the simulator's rig for `--source sim`).
///
///   image_width_px, image_height_px  resolution
///   pan_rad_per_cnt, tilt_rad_per_cnt  the mount's pan_range_rad / tilt_range_rad over the
///                                      0..255 command scale (sensor::PanTiltMount)
///   tilt_min_rad                     tilt at count 0
///   pan_px_per_cnt, tilt_px_per_cnt  fu, fv (px) times those
///   pan_ahead_cmd                    the count at pan 0 rad (camera along the nose)
///   pan/tilt_min/max_cmd             the whole scale, 0..255
///
/// A camera without a pan-tilt mount, or one whose calibration cannot give these, is not
/// servoed: the answer is the reason, for the tracking loop to say once (it then tracks
/// without platform or heading commands).
#pragma once

#include <string>

#include "base/result.h"
#include "control/servoing.h"
#include "sensor/frame_source.h"

namespace vireo::runtime {

/// The ServoConfig for `camera` (heading switch off, options at their defaults), or why the
/// camera cannot be servoed: "cam_track: no pantilt: block in its sensor.yaml (...)".
base::Result<control::ServoConfig, std::string> servo_config(const sensor::CameraInfo& camera);

}  // namespace vireo::runtime
