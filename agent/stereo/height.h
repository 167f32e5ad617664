/// @file
/// Height above the ground from the down-looking stereo pair (paper §4.1, design.md §4): Harris
/// corners in both rectified images, ZNCC matching in the epipolar band with the left/right double
/// check, sub-pixel disparity, depth Z = f b / d, and a robust plane through the points; the
/// plane's distance to the rig is the height whatever the vehicle's tilt. Depth noise grows as
/// sigma_Z = Z^2 sigma_d / (f b); the plane averages it over all inliers.
///
/// Thread-safety: one thread per StereoHeight (it keeps scratch buffers between frames).
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "stereo/match.h"
#include "stereo/noise.h"
#include "stereo/plane.h"
#include "stereo/rig.h"
#include "stereo/zncc.h"

namespace vireo::stereo {

struct HeightConfig {
  CornerConfig corners;
  MatchConfig match;
  PlaneConfig plane;
  NoiseConfig noise;  ///< per-frame noise: smoothing and the patch-texture threshold (issue 19)
};

struct HeightEstimate {
  bool valid = false;
  std::string reason;        ///< why not valid ("stereo: 3 matches, need 15"); empty when valid
  double height_m = 0;       ///< distance of the left camera centre to the ground plane
  double body_height_m = 0;  ///< distance of the body origin to the plane (rig's T_BS)
  Eigen::Vector3d normal_left = Eigen::Vector3d::UnitZ();  ///< plane normal, left camera frame,
                                                           ///< pointing to the ground
  Eigen::Vector3d normal_body = Eigen::Vector3d::UnitZ();  ///< the same in the body frame
  int corners_left = 0, corners_right = 0;
  int matched = 0;           ///< double-checked stereo matches
  int inliers = 0;           ///< of the plane
  double residual_m = 0;     ///< RMS point-to-plane distance of the inliers
  double residual_px = 0;    ///< RMS disparity residual of the inliers
  double noise_sigma = 0;    ///< estimated sensor noise, grey levels (the larger of the two images)
  bool smoothed = false;     ///< the pair was smoothed before corners and ZNCC (noise_sigma high)
  int smoothing_kernel = 0;  ///< its binomial kernel's side (0 = not smoothed, 3 or 5)
  float patch_sigma = 0;     ///< the patch-texture threshold used, grey levels
};

class StereoHeight {
 public:
  StereoHeight(StereoRig rig, HeightConfig config = {});

  /// The estimate for one frame pair (BGR or grey, the calibrated size; an empty or wrongly sized
  /// image gives valid = false and the reason).
  HeightEstimate estimate(const cv::Mat& left, const cv::Mat& right);

  const StereoRig& rig() const { return rig_; }
  const HeightConfig& config() const { return config_; }

  // What the last estimate saw (for odometry and overlays); valid until the next call.
  const cv::Mat& left_grey() const { return grey_left_; }  ///< smoothed when the noise was high
  /// The patch-texture threshold of the last pair (grey levels; CornerConfig::min_patch_sigma
  /// raised to the noise left in the images): temporal ZNCC on left_grey() uses it too.
  float patch_sigma() const { return patch_sigma_; }
  const Features& left_features() const { return left_; }
  const Features& right_features() const { return right_; }
  const std::vector<StereoMatch>& matches() const { return matches_; }
  const std::vector<unsigned char>& plane_inliers() const { return inlier_; }  ///< per match
  /// Left-frame 3D point of each match (triangulated, Z = f b / d).
  const std::vector<Eigen::Vector3d>& points_left_m() const { return points_; }
  /// The last fitted plane (meaningful when the estimate was valid).
  const MetricPlane& plane() const { return plane_; }

 private:
  StereoRig rig_;
  HeightConfig config_;
  cv::Mat grey_left_, grey_right_, smooth_scratch_;
  float patch_sigma_ = 0;
  std::vector<double> noise_scratch_;
  CornerScratch corner_scratch_;
  Features left_, right_;
  MatchScratch scratch_;
  std::vector<StereoMatch> matches_;
  std::vector<Eigen::Vector3d> uvd_, points_;
  std::vector<unsigned char> inlier_;
  MetricPlane plane_;
};

}  // namespace vireo::stereo
