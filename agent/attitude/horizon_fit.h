/// @file
/// The horizon as a plane through unit-sphere points (paper eq. 5), fitted robustly, and the
/// roll and pitch its normal gives in the body frame (design.md §4, the corrected eq. 6).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "geometry/frames.h"

namespace vireo::attitude {

struct PlaneFitConfig {
  /// true: the plane n.X = d (eq. 5, a small circle: absorbs a skyline raised uniformly by hills
  /// or lowered by haze); false: a great circle n.X = 0.
  bool with_offset = true;
  int ransac_iterations = 64;
  double ransac_threshold_rad = 0.012;  ///< inlier band of the great-circle hypotheses
  int refine_iterations = 5;
  double reject_sigmas = 3.0;       ///< refinement: reject beyond this many robust sigmas ...
  double reject_floor_rad = 0.003;  ///< ... but never tighter than this
  std::uint64_t seed = 1;           ///< RANSAC sampling (deterministic)
};

struct PlaneFit {
  bool ok = false;
  std::string reason;  ///< when !ok
  /// Unit normal, camera frame, oriented towards the ground side (the side of +z_camera, the
  /// image centre of the down-facing mirror).
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;   ///< d in n.X = d: sin of the skyline's mean depression
  double rms_rad = 0;  ///< RMS of n.X - d over the inliers (angular residual)
  int inliers = 0;
  std::vector<std::uint8_t> inlier;  ///< per input point
};

/// Robust plane through unit vectors: RANSAC over great circles (two points each) for the
/// inlier set, then total least squares (centroid + smallest eigenvector; through the origin when
/// !with_offset) with iterative MAD-based rejection. Needs >= 3 points.
PlaneFit fit_horizon_plane(const std::vector<Eigen::Vector3d>& sphere_points,
                           const PlaneFitConfig& config = {});

/// Roll and pitch (ZYX Euler) of a body whose "down" (the horizon plane normal, towards the
/// ground) is `down_body`: pitch = -asin(n_x), roll = atan2(n_y, n_z).
/// Precondition: down_body non-zero.
geometry::EulerZyx roll_pitch_from_down(const Eigen::Vector3d& down_body);

}  // namespace vireo::attitude
