#include "sim/sensors.h"

#include <algorithm>
#include <cmath>

namespace vireo::sim {

using geometry::Vec3;
using sensor::GpsSample;
using sensor::OnboardSample;
using sensor::PanTiltSample;
using sensor::StateSample;
using sensor::TruthSample;

ImuBiases::ImuBiases(const ImuBiasParams& p, std::uint64_t seed) {
  for (int i = 0; i < 6; ++i) {
    b_[i] =
        GaussMarkov(i < 3 ? p.gyro_bias_radps : p.accel_bias_mps2, p.tau_s, derive_seed(seed, i));
  }
}

void ImuBiases::step(double dt_s) {
  for (auto& b : b_) b.step(dt_s);
}

Vec3 ImuBiases::gyro() const {
  return {b_[0].value(), b_[1].value(), b_[2].value()};
}
Vec3 ImuBiases::accel() const {
  return {b_[3].value(), b_[4].value(), b_[5].value()};
}

OnboardEstimator::OnboardEstimator(const OnboardParams& p, std::uint64_t seed)
    : p_(p), white_(derive_seed(seed, 100)) {
  att_bias_[0] = GaussMarkov(p.roll_pitch_bias_rad, p.roll_pitch_bias_tau_s, derive_seed(seed, 1));
  att_bias_[1] = GaussMarkov(p.roll_pitch_bias_rad, p.roll_pitch_bias_tau_s, derive_seed(seed, 2));
  att_bias_[2] = GaussMarkov(p.yaw_bias_rad, p.yaw_bias_tau_s, derive_seed(seed, 3));
  for (int i = 0; i < 3; ++i) {
    pos_bias_[i] = GaussMarkov(p.position_bias_m, p.position_bias_tau_s, derive_seed(seed, 10 + i));
  }
}

StateSample OnboardEstimator::estimate(const StateSample& truth, const ImuBiases& biases,
                                       std::int64_t publish_stamp_ns, double dt_s) {
  for (auto& b : att_bias_) b.step(dt_s);
  for (auto& b : pos_bias_) b.step(dt_s);
  StateSample s;
  s.stamp_ns = publish_stamp_ns;
  geometry::EulerZyx e = geometry::euler_from_rotation(truth.world_q_body.toRotationMatrix());
  e.roll_rad += att_bias_[0].value() + p_.roll_pitch_noise_rad * white_.normal();
  e.pitch_rad += att_bias_[1].value() + p_.roll_pitch_noise_rad * white_.normal();
  e.yaw_rad =
      geometry::wrap_pi(e.yaw_rad + att_bias_[2].value() + p_.yaw_noise_rad * white_.normal());
  s.world_q_body = geometry::Quat(geometry::rotation_from_euler(e));
  if (s.world_q_body.w() < 0) s.world_q_body.coeffs() *= -1;
  for (int i = 0; i < 3; ++i) {
    s.world_p_m[i] =
        truth.world_p_m[i] + pos_bias_[i].value() + p_.position_noise_m * white_.normal();
    s.world_v_mps[i] = truth.world_v_mps[i] + p_.velocity_noise_mps * white_.normal();
  }
  const Vec3 bg = biases.gyro(), ba = biases.accel();
  for (int i = 0; i < 3; ++i) {
    s.gyro_bias_radps[i] = bg[i] * (1 + p_.bias_estimate_error * white_.normal());
    s.accel_bias_mps2[i] = ba[i] * (1 + p_.bias_estimate_error * white_.normal());
  }
  return s;
}

Gps::Gps(const GpsParams& p, std::uint64_t seed) : p_(p), white_(derive_seed(seed, 100)) {
  bias_[0] = GaussMarkov(p.horizontal_bias_m, p.bias_tau_s, derive_seed(seed, 1));
  bias_[1] = GaussMarkov(p.horizontal_bias_m, p.bias_tau_s, derive_seed(seed, 2));
  bias_[2] = GaussMarkov(p.vertical_bias_m, p.bias_tau_s, derive_seed(seed, 3));
}

GpsSample Gps::measure(const StateSample& truth, double dt_s) {
  for (auto& b : bias_) b.step(dt_s);
  GpsSample g;
  g.stamp_ns = truth.stamp_ns;
  for (int i = 0; i < 3; ++i) {
    const double white = i == 2 ? p_.vertical_noise_m : p_.horizontal_noise_m;
    g.world_p_m[i] = truth.world_p_m[i] + bias_[i].value() + white * white_.normal();
    g.world_v_mps[i] = truth.world_v_mps[i] + p_.velocity_noise_mps * white_.normal();
  }
  return g;
}

double servo_angle_from_command(const ServoParams& p, double cmd) {
  return p.min_rad + (p.max_rad - p.min_rad) * std::clamp(cmd, 0.0, 255.0) / 255.0;
}

double servo_command_from_angle(const ServoParams& p, double angle_rad) {
  return std::clamp(255.0 * (angle_rad - p.min_rad) / (p.max_rad - p.min_rad), 0.0, 255.0);
}

Servo::Servo(const ServoParams& p, double initial_cmd) : p_(p) {
  command(initial_cmd);
  angle_rad_ = servo_angle_from_command(p_, cmd_);
}

void Servo::command(double cmd) {
  if (std::isfinite(cmd)) cmd_ = std::clamp(cmd, 0.0, 255.0);
}

void Servo::step(double dt_s) {
  const double target = servo_angle_from_command(p_, cmd_);
  double delta = (target - angle_rad_) * (1 - std::exp(-dt_s / p_.lag_s));
  const double limit = p_.max_rate_radps * dt_s;
  delta = std::clamp(delta, -limit, limit);
  angle_rad_ += delta;
}

geometry::Mat3 line_of_sight_R_camera() {
  geometry::Mat3 R;
  // Columns: the camera's x (right), y (down), z (line of sight) in the line-of-sight frame.
  R << 0, 0, 1,  //
      1, 0, 0,   //
      0, 1, 0;
  return R;
}

geometry::Pose pantilt_body_T_camera(const PanTiltParams& p, double pan_rad, double tilt_rad) {
  geometry::Pose T = geometry::Pose::Identity();
  T.translate(p.body_t_platform_m);
  T.rotate(Eigen::AngleAxisd(pan_rad, Vec3::UnitZ()));
  T.rotate(Eigen::AngleAxisd(-tilt_rad, Vec3::UnitY()));
  T.translate(Vec3(p.camera_offset_m, 0, 0));
  T.rotate(line_of_sight_R_camera());
  return T;
}

PanTilt::PanTilt(const PanTiltParams& p)
    : p_(p), pan_(p.pan, p.initial_pan_cmd), tilt_(p.tilt, p.initial_tilt_cmd) {}

void PanTilt::command(double pan_cmd, double tilt_cmd) {
  pan_.command(pan_cmd);
  tilt_.command(tilt_cmd);
}

void PanTilt::step(double dt_s) {
  pan_.step(dt_s);
  tilt_.step(dt_s);
}

PanTiltSample PanTilt::sample(std::int64_t stamp_ns) const {
  return {stamp_ns, pan_.angle_rad(), tilt_.angle_rad(), pan_.command_value(),
          tilt_.command_value()};
}

}  // namespace vireo::sim
