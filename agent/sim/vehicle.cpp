#include "sim/vehicle.h"

#include <algorithm>
#include <cmath>

namespace vireo::sim {

geometry::EulerZyx VehicleState::euler() const {
  return geometry::euler_from_rotation(world_q_body.toRotationMatrix());
}

Mat3 euler_rate_matrix(const geometry::EulerZyx& e) {
  const double sr = std::sin(e.roll_rad), cr = std::cos(e.roll_rad);
  const double sp = std::sin(e.pitch_rad), cp = std::cos(e.pitch_rad);
  Mat3 W;
  W << 1, 0, -sp,      //
      0, cr, sr * cp,  //
      0, -sr, cr * cp;
  return W;
}

ActuatorDemand flight_controller(const VehicleParams& vp, const FlightControllerParams& fc,
                                 const VehicleState& s, const FlightCommand& cmd) {
  const geometry::EulerZyx e = s.euler();
  const Mat3 W = euler_rate_matrix(e);
  const double roll_c = std::clamp(cmd.roll_rad, -fc.max_tilt_rad, fc.max_tilt_rad);
  const double pitch_c = std::clamp(cmd.pitch_rad, -fc.max_tilt_rad, fc.max_tilt_rad);
  const double yaw_rate_c =
      std::clamp(cmd.yaw_rate_radps, -fc.max_yaw_rate_radps, fc.max_yaw_rate_radps);

  // Angle errors and the commanded heading rate, both mapped to body axes.
  const Vec3 body_err = W * Vec3(roll_c - e.roll_rad, pitch_c - e.pitch_rad, 0);
  const Vec3 body_w_c = W * Vec3(0, 0, yaw_rate_c);
  const double kp = fc.attitude_wn_radps * fc.attitude_wn_radps;
  const double kd = 2 * fc.attitude_zeta * fc.attitude_wn_radps;
  const Vec3 Kp(kp, kp, kp);
  const Vec3 Kd(kd, kd, fc.yaw_rate_gain_per_s);
  const Vec3& J = vp.inertia_kgm2;
  const Vec3 w = s.body_w_radps;
  // PD plus feed-forward of the gyroscopic term and of the rotor damping at the commanded rate
  // (so a commanded yaw rate is held without a steady error).
  Vec3 torque = J.cwiseProduct(Kp.cwiseProduct(body_err) + Kd.cwiseProduct(body_w_c - w)) +
                w.cross(J.cwiseProduct(w)) + vp.rotational_drag_nmspr.cwiseProduct(body_w_c);
  for (int i = 0; i < 3; ++i) {
    torque[i] = std::clamp(torque[i], -vp.max_torque_nm[i], vp.max_torque_nm[i]);
  }

  // Collective: vertical speed loop with tilt compensation.
  const double climb_c =
      std::clamp(cmd.climb_rate_mps, -fc.max_climb_rate_mps, fc.max_climb_rate_mps);
  const double vz_c = -climb_c;
  const double az_c = fc.vertical_speed_gain_per_s * (vz_c - s.world_v_mps.z());
  const double tilt = std::max(std::cos(e.roll_rad) * std::cos(e.pitch_rad), 0.3);
  const double thrust = std::clamp(vp.mass_kg * (kGravity_mps2 - az_c) / tilt, 0.0,
                                   vp.max_thrust_factor * vp.mass_kg * kGravity_mps2);
  return {thrust, torque};
}

StateDerivative vehicle_derivative(const VehicleParams& p, const VehicleState& s,
                                   const ActuatorDemand& demand, const Vec3& world_wind_mps) {
  StateDerivative d;
  const Mat3 R = s.world_q_body.toRotationMatrix();
  const Vec3 body_air = R.transpose() * (s.world_v_mps - world_wind_mps);
  const Vec3 body_drag = -p.linear_drag_nspm.cwiseProduct(body_air) -
                         p.quadratic_drag_ns2pm2 * body_air.norm() * body_air;
  const Vec3 body_force = Vec3(0, 0, -s.thrust_n) + body_drag;
  d.p_dot = s.world_v_mps;
  d.v_dot = Vec3(0, 0, kGravity_mps2) + R * body_force / p.mass_kg;
  const Vec3& J = p.inertia_kgm2;
  const Vec3& w = s.body_w_radps;
  const Vec3 net =
      s.body_torque_nm - w.cross(J.cwiseProduct(w)) - p.rotational_drag_nmspr.cwiseProduct(w);
  d.w_dot = net.cwiseQuotient(J);
  const Quat wq(0, w.x(), w.y(), w.z());
  const Quat qd = s.world_q_body * wq;
  d.q_dot = 0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z());
  d.thrust_dot = (demand.thrust_n - s.thrust_n) / p.thrust_lag_s;
  d.torque_dot = (demand.body_torque_nm - s.body_torque_nm) / p.torque_lag_s;
  return d;
}

namespace {

VehicleState advance(const VehicleState& s, const StateDerivative& d, double h) {
  VehicleState r = s;
  r.world_p_m += h * d.p_dot;
  r.world_v_mps += h * d.v_dot;
  r.body_w_radps += h * d.w_dot;
  r.body_torque_nm += h * d.torque_dot;
  r.thrust_n += h * d.thrust_dot;
  r.world_q_body = Quat(s.world_q_body.w() + h * d.q_dot[0], s.world_q_body.x() + h * d.q_dot[1],
                        s.world_q_body.y() + h * d.q_dot[2], s.world_q_body.z() + h * d.q_dot[3]);
  return r;
}

}  // namespace

VehicleState rk4_step(const VehicleParams& p, const VehicleState& s, const ActuatorDemand& demand,
                      const Vec3& wind, double dt) {
  const StateDerivative k1 = vehicle_derivative(p, s, demand, wind);
  const StateDerivative k2 = vehicle_derivative(p, advance(s, k1, dt / 2), demand, wind);
  const StateDerivative k3 = vehicle_derivative(p, advance(s, k2, dt / 2), demand, wind);
  const StateDerivative k4 = vehicle_derivative(p, advance(s, k3, dt), demand, wind);
  StateDerivative sum;
  sum.p_dot = (k1.p_dot + 2 * k2.p_dot + 2 * k3.p_dot + k4.p_dot) / 6;
  sum.v_dot = (k1.v_dot + 2 * k2.v_dot + 2 * k3.v_dot + k4.v_dot) / 6;
  sum.w_dot = (k1.w_dot + 2 * k2.w_dot + 2 * k3.w_dot + k4.w_dot) / 6;
  sum.torque_dot = (k1.torque_dot + 2 * k2.torque_dot + 2 * k3.torque_dot + k4.torque_dot) / 6;
  sum.q_dot = (k1.q_dot + 2 * k2.q_dot + 2 * k3.q_dot + k4.q_dot) / 6;
  sum.thrust_dot = (k1.thrust_dot + 2 * k2.thrust_dot + 2 * k3.thrust_dot + k4.thrust_dot) / 6;
  VehicleState r = advance(s, sum, dt);
  r.world_q_body.normalize();
  if (r.world_q_body.w() < 0) r.world_q_body.coeffs() *= -1;  // one hemisphere: stable output
  return r;
}

VehicleState hover_state(const VehicleParams& p, const Vec3& world_p_m, double yaw_rad) {
  VehicleState s;
  s.world_p_m = world_p_m;
  s.world_q_body = Quat(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()));
  if (s.world_q_body.w() < 0) s.world_q_body.coeffs() *= -1;
  s.thrust_n = p.mass_kg * kGravity_mps2;
  return s;
}

}  // namespace vireo::sim
