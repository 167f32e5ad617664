/// @file
/// The calibrated down-looking stereo pair: two pinhole cameras, the baseline and where the rig
/// sits on the body. Built from the two cameras' sensor.yaml (sensor::CameraInfo). When the pair is
/// not already rectified (different intrinsics, distortion, or rotated axes) the rig carries
/// OpenCV rectification maps (cv::stereoRectify + cv::initUndistortRectifyMap) and `rectify`
/// applies them; the simulator's pair is rectified and costs a grey conversion only.
///
/// Frames: `left` is the (rectified) left camera, OpenCV convention (x right, y down, z along the
/// axis). After rectification the right camera sits at +baseline_m along left x.
#pragma once

#include <opencv2/core/mat.hpp>

#include <string>

#include "base/result.h"
#include "camera/pinhole.h"
#include "geometry/frames.h"
#include "sensor/frame_source.h"

namespace vireo::stereo {

struct StereoRig {
  camera::PinholeCamera camera;  ///< the rectified pinhole model of both images (no distortion)
  double baseline_m = 0;         ///< > 0
  geometry::Pose body_T_left = geometry::Pose::Identity();   ///< rectified left camera on the body
  geometry::Pose left_T_right = geometry::Pose::Identity();  ///< as calibrated (before rectifying)
  bool needs_rectification = false;
  cv::Mat map_left_x, map_left_y, map_right_x, map_right_y;  ///< CV_32FC1 when needed

  /// fu * baseline: disparity (px) times depth (m).
  double fb() const { return camera.fu * baseline_m; }

  /// Grey (CV_8UC1), rectified images from the cameras' frames (CV_8UC3 BGR or CV_8UC1).
  /// Preconditions: both images of the calibrated size. `out_*` are reused between calls.
  void rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat& out_left,
               cv::Mat& out_right) const;
};

/// The rig from two pinhole sensor.yaml calibrations. Errors name the field: "stereo: cam_right
/// resolution 640x480 differs from cam_left 320x240", "stereo: baseline (|T_BS translation
/// difference|) is 0 m, need > 1 mm".
base::Result<StereoRig, std::string> make_rig(const sensor::CameraInfo& left,
                                              const sensor::CameraInfo& right);

}  // namespace vireo::stereo
