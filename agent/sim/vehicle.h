/// @file
/// Rigid-body dynamics of a small helicopter and its flight controller (the inner attitude PD loop
/// and a vertical-speed loop). World frame NED, body frame FRD, world_R_body as a unit quaternion;
/// see docs/simulator.md for the equations, the gains and the documented step response.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/frames.h"

namespace vireo::sim {

using geometry::Mat3;
using geometry::Quat;
using geometry::Vec3;

inline constexpr double kGravity_mps2 = 9.80665;

struct VehicleParams {
  double mass_kg = 12.0;                      ///< an SR20-class electric helicopter with payload
  Vec3 inertia_kgm2{0.27, 0.50, 0.42};        ///< principal moments about body x, y, z
  Vec3 linear_drag_nspm{0.9, 1.2, 2.0};       ///< body-axis linear drag, N per m/s of airspeed
  double quadratic_drag_ns2pm2 = 0.25;        ///< isotropic quadratic drag, N per (m/s)^2
  Vec3 rotational_drag_nmspr{0.4, 0.4, 0.3};  ///< body-rate damping, N m per rad/s
  double thrust_lag_s = 0.05;                 ///< collective/rotor thrust response
  double torque_lag_s = 0.025;                ///< cyclic/tail rotor moment response
  double max_thrust_factor = 2.0;             ///< thrust limit as a multiple of m g
  Vec3 max_torque_nm{12.0, 18.0, 8.0};
};

/// The inner loops' tuning. Roll and pitch: PD with Kp = wn^2, Kd = 2 zeta wn (scaled by inertia),
/// a second-order response; yaw: a rate loop with time constant 1/yaw_rate_gain.
struct FlightControllerParams {
  double attitude_wn_radps = 8.0;
  double attitude_zeta = 0.7;
  double yaw_rate_gain_per_s = 8.0;
  double vertical_speed_gain_per_s = 2.5;
  double max_tilt_rad = 0.61;  ///< 35 deg: the command is clamped here
  double max_yaw_rate_radps = 2.0;
  double max_climb_rate_mps = 3.0;
};

/// What the flight controller tracks (from a pilot, the position loop, or the visual loop).
struct FlightCommand {
  double roll_rad = 0;
  double pitch_rad = 0;
  double yaw_rate_radps = 0;  ///< heading (Euler yaw) rate
  double climb_rate_mps = 0;  ///< up positive (the opposite of NED z velocity)
};

/// The rigid body and its actuator states.
struct VehicleState {
  Vec3 world_p_m = Vec3::Zero();    ///< position of the body origin, NED
  Vec3 world_v_mps = Vec3::Zero();  ///< velocity, NED
  Quat world_q_body = Quat::Identity();
  Vec3 body_w_radps = Vec3::Zero();  ///< angular rate in the body frame
  double thrust_n = 0;               ///< current rotor thrust along body -z
  Vec3 body_torque_nm = Vec3::Zero();

  geometry::EulerZyx euler() const;
};

/// The actuator demands the flight controller computes.
struct ActuatorDemand {
  double thrust_n = 0;
  Vec3 body_torque_nm = Vec3::Zero();
};

/// Body rates from ZYX Euler rates: w = W(roll, pitch) * (roll', pitch', yaw').
Mat3 euler_rate_matrix(const geometry::EulerZyx& e);

/// The flight controller: PD on roll and pitch, P on yaw rate, P on vertical speed with tilt
/// compensation of the collective. Pure: a function of the state and the command.
ActuatorDemand flight_controller(const VehicleParams& vehicle, const FlightControllerParams& fc,
                                 const VehicleState& s, const FlightCommand& cmd);

/// State derivative (actuator states included) for a demand held constant over the step.
struct StateDerivative {
  Vec3 p_dot, v_dot, w_dot, torque_dot;
  Eigen::Vector4d q_dot;  ///< w, x, y, z
  double thrust_dot = 0;
};
StateDerivative vehicle_derivative(const VehicleParams& p, const VehicleState& s,
                                   const ActuatorDemand& demand, const Vec3& world_wind_mps);

/// One classical RK4 step of dt_s with the demand and wind held; the quaternion is renormalised.
VehicleState rk4_step(const VehicleParams& p, const VehicleState& s, const ActuatorDemand& demand,
                      const Vec3& world_wind_mps, double dt_s);

/// A hovering state at a position and heading (thrust = m g, no rates).
VehicleState hover_state(const VehicleParams& p, const Vec3& world_p_m, double yaw_rad);

}  // namespace vireo::sim
