/// @file
/// How a state (onboard IMU/EKF or truth, NED) becomes comparable with the stereo odometry, which
/// reports x ahead, y right and yaw relative to its first frame's level heading frame. The same
/// transform as vireo-score's score_stereo: the state's displacement since a start moment, rotated
/// by the state's yaw at that moment. Pure code: values in, values out.
#pragma once

namespace vireo::gsstereo {

/// A state's horizontal pose: position north/east of home (m), yaw from north towards east (rad).
struct NedPose {
  double north_m = 0;
  double east_m = 0;
  double yaw_rad = 0;
};

/// A pose in the stereo odometry's frame: the first stereo frame's level heading frame.
struct LevelPose {
  double x_m = 0;      ///< ahead
  double y_m = 0;      ///< right
  double yaw_rad = 0;  ///< relative to the first frame, unwrapped
};

/// The start moment both sides are tied together at: the reference's state then, and the stereo
/// pose then (0, 0, 0 when it is the stereo's first frame; something else when the ground station
/// joined a flight already under way).
struct StartFrame {
  NedPose reference;
  LevelPose stereo;
};

/// `now` in the stereo's frame: the displacement since `start.reference`, rotated by the start yaw
/// into the start's level heading frame (x ahead, y right), then placed at the stereo's start pose.
/// Yaw is start.stereo.yaw_rad + (now.yaw_rad - start.reference.yaw_rad), the difference wrapped
/// to [-pi, pi) (charts unwrap it against the previous point).
LevelPose reference_in_stereo_frame(const StartFrame& start, const NedPose& now);

/// Linear interpolation from `a` (w = 0) to `b` (w = 1); yaw along the shorter arc, in [-pi, pi).
NedPose interpolate(const NedPose& a, const NedPose& b, double w);

/// `angle_rad` wrapped to [-pi, pi).
double wrap_pi(double angle_rad);

}  // namespace vireo::gsstereo
