/// @file
/// Sensor models: the onboard IMU/EKF state (what the paper plots as "IMU values"), GPS, and the
/// pan-tilt camera platform with its two servos.
#pragma once

#include <array>
#include <cstdint>

#include "geometry/frames.h"
#include "sensor/samples.h"
#include "sim/random.h"

namespace vireo::sim {

/// The vehicle's own state estimate: the true rigid-body state, delayed by the filter's latency,
/// with white noise and slowly drifting biases (first-order Gauss–Markov) on attitude, position
/// and velocity. It does not see the airframe's vibration (the EKF filters it out).
struct OnboardParams {
  double rate_hz = 100;
  double latency_s = 0.02;
  double roll_pitch_noise_rad = geometry::rad(0.10);
  double roll_pitch_bias_rad = geometry::rad(0.30);  ///< stationary sigma of the drift
  double roll_pitch_bias_tau_s = 60;
  double yaw_noise_rad = geometry::rad(0.20);
  double yaw_bias_rad = geometry::rad(1.0);
  double yaw_bias_tau_s = 120;
  double position_noise_m = 0.05;
  double position_bias_m = 0.5;
  double position_bias_tau_s = 20;
  double velocity_noise_mps = 0.05;
  double bias_estimate_error = 0.1;  ///< relative error of the estimated IMU biases
};

/// The true IMU biases of the simulated vehicle (recorded in the ground truth, as EuRoC does).
struct ImuBiasParams {
  double gyro_bias_radps = 0.003;  ///< stationary sigma
  double accel_bias_mps2 = 0.05;
  double tau_s = 600;
};

class ImuBiases {
 public:
  ImuBiases() = default;
  ImuBiases(const ImuBiasParams& p, std::uint64_t seed);
  void step(double dt_s);
  geometry::Vec3 gyro() const;
  geometry::Vec3 accel() const;

 private:
  std::array<GaussMarkov, 6> b_;
};

class OnboardEstimator {
 public:
  OnboardEstimator() = default;
  OnboardEstimator(const OnboardParams& p, std::uint64_t seed);
  /// The estimate published at `delayed_truth.stamp_ns + latency`: `delayed_truth` is the true
  /// rigid-body state at the delayed instant, `biases` the true IMU biases; dt_s since the last
  /// call.
  sensor::StateSample estimate(const sensor::StateSample& delayed_truth, const ImuBiases& biases,
                               std::int64_t publish_stamp_ns, double dt_s);
  const OnboardParams& params() const { return p_; }

 private:
  OnboardParams p_;
  Rng white_;
  std::array<GaussMarkov, 3> att_bias_;
  std::array<GaussMarkov, 3> pos_bias_;
};

struct GpsParams {
  double rate_hz = 5;
  double horizontal_noise_m = 0.3;  ///< white
  double vertical_noise_m = 0.6;
  double horizontal_bias_m = 0.8;  ///< slow (multipath, ephemeris) drift, stationary sigma
  double vertical_bias_m = 1.5;
  double bias_tau_s = 60;
  double velocity_noise_mps = 0.1;
};

class Gps {
 public:
  Gps() = default;
  Gps(const GpsParams& p, std::uint64_t seed);
  sensor::GpsSample measure(const sensor::StateSample& truth, double dt_s);
  const GpsParams& params() const { return p_; }

 private:
  GpsParams p_;
  Rng white_;
  std::array<GaussMarkov, 3> bias_;
};

/// One servo: command 0..255 maps linearly to [min_rad, max_rad]; the shaft follows the commanded
/// angle with a first-order lag (time constant lag_s) whose rate is limited to max_rate_radps.
struct ServoParams {
  double min_rad = -geometry::kPi / 2;
  double max_rad = geometry::kPi / 2;
  double max_rate_radps = geometry::rad(120);
  double lag_s = 0.08;
};

double servo_angle_from_command(const ServoParams& p, double cmd_0_255);
double servo_command_from_angle(const ServoParams& p, double angle_rad);

class Servo {
 public:
  Servo() = default;
  Servo(const ServoParams& p, double initial_cmd);
  /// Clamped to 0..255; non-finite commands are ignored.
  void command(double cmd_0_255);
  void step(double dt_s);
  double angle_rad() const { return angle_rad_; }
  double command_value() const { return cmd_; }
  const ServoParams& params() const { return p_; }

 private:
  ServoParams p_;
  double cmd_ = 127.5;
  double angle_rad_ = 0;
};

/// The pan-tilt platform. Pan turns about the platform's z axis (down; positive = camera turns
/// right), tilt about the panned y axis (positive = camera looks down). The platform frame is
/// body-aligned (FRD) at body_t_platform; the camera's optical frame (z along the line of sight,
/// x right, y down) sits at platform_t_camera along the line of sight. So
///   body_T_camera(pan, tilt) = T(body_t_platform) * Rz(pan) * Ry(-tilt) * T(x_los) * R_los_cam.
struct PanTiltParams {
  /// pan 0..255 = -90..+90 deg, 127.5 = straight ahead.
  ServoParams pan{-geometry::kPi / 2, geometry::kPi / 2, geometry::rad(120), 0.08};
  /// tilt 0..255 = -30 (up) .. +90 (straight down) deg.
  ServoParams tilt{-geometry::kPi / 6, geometry::kPi / 2, geometry::rad(120), 0.08};
  geometry::Vec3 body_t_platform_m{0.15, 0.0, 0.25};
  double camera_offset_m =
      0.04;  ///< from the tilt axis to the camera centre, along the line of sight
  double initial_pan_cmd = 127.5;
  double initial_tilt_cmd = 159.375;  ///< 45 deg down
};

/// R_los_cam: the camera optical frame in the line-of-sight frame (x ahead, y right, z down).
geometry::Mat3 line_of_sight_R_camera();

/// body_T_camera of the platform's camera at the given servo angles.
geometry::Pose pantilt_body_T_camera(const PanTiltParams& p, double pan_rad, double tilt_rad);

class PanTilt {
 public:
  PanTilt() = default;
  explicit PanTilt(const PanTiltParams& p);
  void command(double pan_cmd, double tilt_cmd);
  void step(double dt_s);
  double pan_rad() const { return pan_.angle_rad(); }
  double tilt_rad() const { return tilt_.angle_rad(); }
  geometry::Pose body_T_camera() const { return pantilt_body_T_camera(p_, pan_rad(), tilt_rad()); }
  sensor::PanTiltSample sample(std::int64_t stamp_ns) const;
  const PanTiltParams& params() const { return p_; }

 private:
  PanTiltParams p_;
  Servo pan_, tilt_;
};

}  // namespace vireo::sim
