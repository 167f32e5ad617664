#include "stereo/stereo_reference.h"

#include <cmath>
#include <numbers>

namespace vireo::gsstereo {

double wrap_pi(double angle_rad) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  return angle_rad - kTwoPi * std::floor((angle_rad + std::numbers::pi) / kTwoPi);
}

LevelPose reference_in_stereo_frame(const StartFrame& start, const NedPose& now) {
  const double d_north_m = now.north_m - start.reference.north_m;
  const double d_east_m = now.east_m - start.reference.east_m;
  // NED -> the start's level heading frame: rotate by -yaw about down.
  const double c0 = std::cos(start.reference.yaw_rad), s0 = std::sin(start.reference.yaw_rad);
  const double ahead_m = c0 * d_north_m + s0 * d_east_m;
  const double right_m = -s0 * d_north_m + c0 * d_east_m;
  // The start heading frame sits at the stereo's start pose in the stereo frame.
  const double c1 = std::cos(start.stereo.yaw_rad), s1 = std::sin(start.stereo.yaw_rad);
  LevelPose p;
  p.x_m = start.stereo.x_m + c1 * ahead_m - s1 * right_m;
  p.y_m = start.stereo.y_m + s1 * ahead_m + c1 * right_m;
  p.yaw_rad = start.stereo.yaw_rad + wrap_pi(now.yaw_rad - start.reference.yaw_rad);
  return p;
}

NedPose interpolate(const NedPose& a, const NedPose& b, double w) {
  NedPose p;
  p.north_m = a.north_m + w * (b.north_m - a.north_m);
  p.east_m = a.east_m + w * (b.east_m - a.east_m);
  p.yaw_rad = wrap_pi(a.yaw_rad + w * wrap_pi(b.yaw_rad - a.yaw_rad));
  return p;
}

}  // namespace vireo::gsstereo
