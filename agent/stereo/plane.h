/// @file
/// The robust ground plane of the stereo points, fitted where the noise is homogeneous: in
/// (u, v, disparity) space. A 3D plane n.X = h seen by a rectified pair is exactly an affine
/// disparity field d = a u + b v + c, and disparity noise is the same everywhere (sigma_d ~ 0.1 px)
/// while depth noise grows as Z^2. So RANSAC (3-point samples) finds the inliers by their
/// disparity residual and a least-squares refit on them gives the maximum-likelihood plane; the
/// metric plane (normal, distance) follows in closed form.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "camera/pinhole.h"

namespace vireo::stereo {

/// d = a u + b v + c (pixels).
struct DisparityPlane {
  double a = 0, b = 0, c = 0;
  double at(double u, double v) const { return a * u + b * v + c; }
};

/// n . X = distance_m in the left camera frame, n unit and pointing from the camera to the plane.
struct MetricPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double distance_m = 0;
};

struct PlaneConfig {
  int ransac_iterations = 64;
  double inlier_tol_px = 0.4;  ///< disparity residual of an inlier
  int min_inliers = 15;
  double min_inlier_fraction = 0.4;
  double max_tilt_rad = 1.05;  ///< between the plane normal and the optical axis (60 deg)
  std::uint64_t seed = 1;      ///< RANSAC samples (deterministic)
};

struct PlaneFit {
  bool valid = false;
  std::string reason;
  DisparityPlane disparity;
  MetricPlane metric;
  int inliers = 0;
  double residual_px = 0;  ///< RMS disparity residual of the inliers
};

/// The metric plane of a disparity plane for a rectified pair (camera: the rectified model).
/// Precondition: the plane is in front of the camera (some d > 0 in the image).
MetricPlane metric_plane(const DisparityPlane& p, const camera::PinholeCamera& camera,
                         double baseline_m);
/// The disparity plane of a metric plane (the inverse of metric_plane).
DisparityPlane disparity_plane(const MetricPlane& p, const camera::PinholeCamera& camera,
                               double baseline_m);

/// Robust plane through points (u, v, d). `inlier` gets one flag per point.
PlaneFit fit_plane(const std::vector<Eigen::Vector3d>& uvd, const camera::PinholeCamera& camera,
                   double baseline_m, const PlaneConfig& config,
                   std::vector<unsigned char>& inlier);

}  // namespace vireo::stereo
