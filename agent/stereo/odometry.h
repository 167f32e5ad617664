/// @file
/// Height, x, y and yaw from the down-looking stereo pair (paper §4.2, design.md §4): each frame
/// pair gives the ground plane (StereoHeight) and 3D corners; corners are matched to a keyframe's
/// by ZNCC (> 0.85) around where the predicted motion puts them; the rigid motion comes from those
/// correspondences (RANSAC + SVD fit), refined by ICP with closest points from a k-d tree, and is
/// chained into the pose relative to the first frame. Why correspondences first: on flat ground,
/// closest-point ICP alone cannot see a slide along the plane (docs/stereo.md).
///
/// Output frame: the first valid frame's level heading frame — origin at the body origin then,
/// x ahead, y right (level), z down; yaw about that z. Height is absolute every frame (the plane),
/// x, y and yaw are dead-reckoned and drift (slowest when the keyframe can be kept).
///
/// Thread-safety: one thread per StereoOdometry.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "stereo/height.h"
#include "stereo/icp.h"

namespace vireo::stereo {

struct OdometryConfig {
  HeightConfig height;
  float min_zncc = 0.85f;             ///< temporal matches (the paper's threshold)
  double search_radius_px = 10;       ///< around the predicted position
  double wide_search_radius_px = 40;  ///< when the prediction finds too few matches
  /// When the predicted search finds too few matches, search again (at search_radius_px) around
  /// corrected predictions before the wide search: the prediction moved by the whole image's
  /// shift against the reference (phase correlation), and both turned about the optical axis in
  /// steps of reseed_turn_step_deg up to reseed_turn_steps each way; the most matches win. Low
  /// down the image moves fastest (speed / height), and a turn or gust that starts puts the
  /// constant-velocity prediction 15-35 px off (docs/stereo.md, issue 13).
  bool reseed_search = true;
  double reseed_turn_step_deg = 3;
  int reseed_turn_steps = 4;
  double min_shift_response = 0.02;  ///< phase-correlation peak below this: no correction
  double ransac_tol_px = 1.5;        ///< inlier tolerance, as image distance at the height
  int ransac_iterations = 80;
  int min_inliers = 12;           ///< below: the motion of this frame is not valid
  int keyframe_min_inliers = 60;  ///< below: the current frame becomes the keyframe
  /// Frames whose motion is lost keep the last good keyframe for this many frames, so the next
  /// frame that matches is registered against it and the loss costs no drift; only after that
  /// does a lost frame (at its predicted pose) become the keyframe.
  int max_lost_frames_on_key = 5;
  bool plane_depth = true;  ///< ground corners take their depth from the plane
  bool refine_icp = true;
  IcpConfig icp;

  /// The settings before issue 13: 300 corners in 8-px cells, an uncapped threshold, no
  /// re-seeded search. They lose motion low over sparse texture (docs/stereo.md); kept to
  /// reproduce that and for the dropout test, where sparse corners make the keyframe matter.
  static OdometryConfig sparse_corners() {
    OdometryConfig c;
    c.height.corners.max_corners = 300;
    c.height.corners.cell_px = 8;
    c.height.corners.median_cap = 0;
    c.reseed_search = false;
    return c;
  }
};

struct OdometryEstimate {
  std::int64_t stamp_ns = 0;
  bool valid = false;        ///< height and motion both valid
  std::string reason;        ///< why not valid; empty when valid
  double height_m = 0;       ///< left camera to the ground plane (this frame)
  double body_height_m = 0;  ///< body origin to the ground plane (this frame)
  double x_m = 0, y_m = 0;   ///< body origin, first frame's level heading frame
  double z_m = 0;            ///< dead-reckoned (down), for checks; prefer body_height_m
  double yaw_rad = 0;        ///< relative to the first frame, unwrapped
  bool motion_valid = false;
  int motion_matches = 0;  ///< temporal ZNCC matches used
  int motion_inliers = 0;
  double motion_rms_m = 0;
  int icp_iterations = 0;
  bool keyframe = false;  ///< this frame became the keyframe
  HeightEstimate height;
};

class StereoOdometry {
 public:
  explicit StereoOdometry(StereoRig rig, OdometryConfig config = {});

  /// One frame pair (BGR or grey). Stamps must increase.
  OdometryEstimate update(const cv::Mat& left, const cv::Mat& right, std::int64_t stamp_ns);
  /// Forgets the first frame: the next valid frame starts a new origin.
  void reset();

  const StereoHeight& height_estimator() const { return height_; }
  /// Pose of the current left camera in the first one's frame.
  const Eigen::Isometry3d& first_T_camera() const { return first_T_cur_; }

 private:
  /// Corners of one frame with their 3D points (left camera frame) and patches.
  struct View {
    std::vector<cv::Point2f> px;
    std::vector<Eigen::Vector3d> points;
    std::vector<float> patches;
    std::vector<double> depth_z;  ///< >0: fixed triangulated depth; 0: depth from the plane
    bool plane_valid = false;
    MetricPlane plane;
    cv::Mat grey;
    std::int64_t stamp_ns = 0;
  };
  struct Motion {
    bool valid = false;
    Eigen::Isometry3d cur_T_ref = Eigen::Isometry3d::Identity();
    int matches = 0, inliers = 0, icp_iterations = 0;
    double rms_m = 0;
  };

  void make_view(View& v, std::int64_t stamp_ns);
  std::optional<Eigen::Isometry3d> shifted_prediction(const View& ref, const View& cur,
                                                      const Eigen::Isometry3d& cur_T_ref_pred);
  Motion estimate_motion(const View& ref, const View& cur, const Eigen::Isometry3d& cur_T_ref_pred);
  void match(const View& ref, const View& cur, const Eigen::Isometry3d& cur_T_ref, double radius);
  Eigen::Vector3d point_at(const View& v, double u, double v_px, double depth_z) const;
  OdometryEstimate output(OdometryEstimate e);

  StereoHeight height_;
  OdometryConfig config_;
  Eigen::Isometry3d body_T_cam_;
  int radius_ = 4;

  bool started_ = false;
  View key_, prev_, cur_;
  Eigen::Isometry3d first_T_key_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d first_T_prev_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d first_T_cur_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d velocity_ = Eigen::Isometry3d::Identity();  ///< prev_T_cur of the last step
  double velocity_dt_s_ = 0;
  int lost_on_key_ = 0;  ///< consecutive lost frames since the keyframe was last matched
  Eigen::Matrix3d level_R_body0_ = Eigen::Matrix3d::Identity();
  double yaw_rad_ = 0;

  // Scratch.
  std::vector<int> match_of_corner_;
  Pairs pairs_, icp_pairs_;
  Points src_, dst_, dst_cloud_;
  std::vector<int> dst_index_;
  std::vector<unsigned char> inlier_;
  std::vector<int> best_cur_, best_ref_;
  std::vector<float> best_cur_s_, best_ref_s_;
  std::vector<Eigen::Vector2d> predicted_;
  std::vector<unsigned char> predicted_ok_;
  std::vector<int> cell_start_, cell_items_;
  KdTree tree_;
  cv::Mat shift_a_, shift_b_, shift_window_;
  Pairs best_pairs_;
  Points best_dst_;
  std::vector<int> best_index_;
};

}  // namespace vireo::stereo
