/// @file
/// The vehicle-state samples a source emits besides camera frames (the simulator, a dataset).
/// Frames and units as in design.md §3.2: world NED, body FRD, world_q_body Hamilton; stamps in
/// nanoseconds of simulated time.
#pragma once

#include <cstdint>

#include "geometry/frames.h"

namespace vireo::sensor {

/// A vehicle state in the EuRoC `state_groundtruth_estimate0` columns.
struct StateSample {
  std::int64_t stamp_ns = 0;
  geometry::Vec3 world_p_m = geometry::Vec3::Zero();
  geometry::Quat world_q_body = geometry::Quat::Identity();
  geometry::Vec3 world_v_mps = geometry::Vec3::Zero();
  geometry::Vec3 gyro_bias_radps = geometry::Vec3::Zero();  ///< b_w, body frame
  geometry::Vec3 accel_bias_mps2 = geometry::Vec3::Zero();  ///< b_a, body frame
};

/// The two state streams share columns; these name which one a sample belongs to.
struct TruthSample : StateSample {};    ///< state_groundtruth_estimate0
struct OnboardSample : StateSample {};  ///< state_onboard0: the vehicle's own IMU/EKF estimate

struct GpsSample {
  std::int64_t stamp_ns = 0;
  geometry::Vec3 world_p_m = geometry::Vec3::Zero();  ///< NED relative to the home point
  geometry::Vec3 world_v_mps = geometry::Vec3::Zero();
};

/// The pan-tilt platform's reported servo positions and the commands it was given.
struct PanTiltSample {
  std::int64_t stamp_ns = 0;
  double pan_rad = 0;
  double tilt_rad = 0;
  double pan_cmd = 0;   ///< 0..255
  double tilt_cmd = 0;  ///< 0..255
};

}  // namespace vireo::sensor
