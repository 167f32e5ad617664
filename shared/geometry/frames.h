/// @file
/// Frames and rotations used across Vireo. World frame NED (x north, y east, z down), body frame
/// FRD (x forward, y right, z down). Rotations are named `a_R_b` (maps b coordinates to a),
/// poses `a_T_b`; Euler angles are ZYX (yaw about z, then pitch about y, then roll about x).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vireo::geometry {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using Pose = Eigen::Isometry3d;

inline constexpr double kPi = 3.14159265358979323846;

struct EulerZyx {
  double roll_rad = 0;
  double pitch_rad = 0;
  double yaw_rad = 0;
};

/// world_R_body from ZYX Euler angles: Rz(yaw) * Ry(pitch) * Rx(roll).
Mat3 rotation_from_euler(const EulerZyx& e);
/// The ZYX Euler angles of a rotation; pitch in [-pi/2, pi/2], roll and yaw in (-pi, pi].
/// At pitch = ±pi/2 (gimbal lock) roll is returned as 0 and yaw carries the rest.
EulerZyx euler_from_rotation(const Mat3& world_R_body);

/// An angle wrapped to (-pi, pi].
double wrap_pi(double angle_rad);
/// The value of `angle_rad` (any branch) closest to `reference_rad`: for continuous yaw.
double unwrap_near(double angle_rad, double reference_rad);

inline double deg(double rad) {
  return rad * 180.0 / kPi;
}
inline double rad(double deg) {
  return deg * kPi / 180.0;
}

}  // namespace vireo::geometry
