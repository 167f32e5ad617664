/// @file
/// Stereo pair calibration from checkerboard views: each camera alone (cv::calibrateCamera), then
/// the pair with those intrinsics fixed (cv::stereoCalibrate), OpenCV's pinhole model with
/// radial-tangential distortion [k1, k2, p1, p2] (no k3).
///
/// Frames: OpenCV's camera frames (x right, y down, z along the axis); `left_T_right` maps right
/// camera coordinates to left camera coordinates, so its translation is the right camera's centre
/// in the left frame (about (+baseline, 0, 0) for a side-by-side pair).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core/types.hpp>

#include "base/result.h"
#include "calibrate/board.h"
#include "camera/pinhole.h"
#include "geometry/frames.h"

namespace vireo::calibrate {

inline constexpr int kMinStereoPairs = 4;

/// One pair of images of the same board pose, both with the board found.
struct StereoView {
  View left, right;
};

struct StereoCalibration {
  camera::PinholeCamera left, right;
  geometry::Pose left_T_right = geometry::Pose::Identity();
  double baseline_m = 0;   ///< |left_T_right translation|
  double rms_px = 0;       ///< stereoCalibrate's RMS over both images of every pair
  double left_rms_px = 0;  ///< each camera alone
  double right_rms_px = 0;
  std::vector<std::string> used;  ///< "left.png + right.png"
};

struct StereoOptions {
  bool estimate_distortion = true;  ///< false: k1 = k2 = p1 = p2 = 0 (fixed)
};

/// Errors: too few pairs, corner counts that do not match the board, OpenCV failing.
base::Result<StereoCalibration, std::string> calibrate_stereo(const std::vector<StereoView>& views,
                                                              const Board& board,
                                                              cv::Size image_size,
                                                              const StereoOptions& options = {});

}  // namespace vireo::calibrate
