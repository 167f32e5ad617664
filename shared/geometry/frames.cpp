#include "geometry/frames.h"

#include <algorithm>
#include <cmath>

namespace vireo::geometry {

Mat3 rotation_from_euler(const EulerZyx& e) {
  return (Eigen::AngleAxisd(e.yaw_rad, Vec3::UnitZ()) *
          Eigen::AngleAxisd(e.pitch_rad, Vec3::UnitY()) *
          Eigen::AngleAxisd(e.roll_rad, Vec3::UnitX()))
      .toRotationMatrix();
}

EulerZyx euler_from_rotation(const Mat3& R) {
  EulerZyx e;
  const double s = std::clamp(-R(2, 0), -1.0, 1.0);
  e.pitch_rad = std::asin(s);
  if (std::abs(s) > 1.0 - 1e-12) {
    e.roll_rad = 0;
    e.yaw_rad = std::atan2(-R(0, 1), R(1, 1));
  } else {
    e.roll_rad = std::atan2(R(2, 1), R(2, 2));
    e.yaw_rad = std::atan2(R(1, 0), R(0, 0));
  }
  return e;
}

double wrap_pi(double a) {
  a = std::remainder(a, 2 * kPi);  // in [-pi, pi]
  return a <= -kPi ? a + 2 * kPi : a;
}

double unwrap_near(double a, double reference) {
  return reference + wrap_pi(a - reference);
}

}  // namespace vireo::geometry
