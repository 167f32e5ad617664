#include "calibrate/stereo.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include <cmath>

namespace vireo::calibrate {

namespace {

camera::PinholeCamera pinhole(const cv::Mat& K, const cv::Mat& D, cv::Size size) {
  camera::PinholeCamera c;
  c.width = size.width;
  c.height = size.height;
  c.fu = K.at<double>(0, 0);
  c.fv = K.at<double>(1, 1);
  c.cu = K.at<double>(0, 2);
  c.cv = K.at<double>(1, 2);
  const cv::Mat d = D.reshape(1, 1);
  c.k1 = d.at<double>(0);
  c.k2 = d.at<double>(1);
  c.p1 = d.at<double>(2);
  c.p2 = d.at<double>(3);
  return c;
}

// The right image's corners in the left image's order. A board with an odd number of squares
// both ways looks the same turned by 180 degrees, and the detector may also walk the rows or the
// columns the other way: compare the row and column directions of the two images (cameras of a
// pair look the same way) and reverse whichever disagrees.
std::vector<cv::Point2d> match_order(const std::vector<cv::Point2d>& left,
                                     std::vector<cv::Point2d> right, const Board& b) {
  const auto at = [&](const std::vector<cv::Point2d>& c, int i, int j) {
    return c[j * b.cols + i];
  };
  const cv::Point2d lrow = at(left, b.cols - 1, 0) - at(left, 0, 0);
  const cv::Point2d lcol = at(left, 0, b.rows - 1) - at(left, 0, 0);
  const bool flip_i = (at(right, b.cols - 1, 0) - at(right, 0, 0)).dot(lrow) < 0;
  const bool flip_j = (at(right, 0, b.rows - 1) - at(right, 0, 0)).dot(lcol) < 0;
  if (!flip_i && !flip_j) return right;
  std::vector<cv::Point2d> out(right.size());
  for (int j = 0; j < b.rows; ++j) {
    for (int i = 0; i < b.cols; ++i) {
      out[j * b.cols + i] = at(right, flip_i ? b.cols - 1 - i : i, flip_j ? b.rows - 1 - j : j);
    }
  }
  return out;
}

}  // namespace

base::Result<StereoCalibration, std::string> calibrate_stereo(const std::vector<StereoView>& views,
                                                              const Board& board,
                                                              cv::Size image_size,
                                                              const StereoOptions& options) {
  if (static_cast<int>(views.size()) < kMinStereoPairs) {
    return "stereo: " + std::to_string(views.size()) +
           " pairs with the board in both images, need at least " + std::to_string(kMinStereoPairs);
  }
  const std::vector<cv::Point3f> board_points = [&] {
    std::vector<cv::Point3f> p;
    for (const cv::Point3d& q : object_points(board)) p.emplace_back(q);
    return p;
  }();
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> left, right;
  StereoCalibration out;
  for (const StereoView& v : views) {
    for (const View* side : {&v.left, &v.right}) {
      if (static_cast<int>(side->corners.size()) != board.corners()) {
        return "stereo: " + side->name + ": " + std::to_string(side->corners.size()) +
               " corners, expected " + std::to_string(board.corners());
      }
    }
    object.push_back(board_points);
    left.emplace_back(v.left.corners.begin(), v.left.corners.end());
    const std::vector<cv::Point2d> r = match_order(v.left.corners, v.right.corners, board);
    right.emplace_back(r.begin(), r.end());
    out.used.push_back(v.left.name + " + " + v.right.name);
  }
  // k3 is not part of the radial-tangential model Vireo's files carry.
  int flags = cv::CALIB_FIX_K3;
  if (!options.estimate_distortion) {
    flags |= cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_ZERO_TANGENT_DIST;
  }
  cv::Mat K1, D1 = cv::Mat::zeros(1, 5, CV_64F), K2, D2 = cv::Mat::zeros(1, 5, CV_64F);
  cv::Mat R, T, E, F;
  const cv::TermCriteria term(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-12);
  try {
    std::vector<cv::Mat> rvecs, tvecs;
    out.left_rms_px =
        cv::calibrateCamera(object, left, image_size, K1, D1, rvecs, tvecs, flags, term);
    out.right_rms_px =
        cv::calibrateCamera(object, right, image_size, K2, D2, rvecs, tvecs, flags, term);
    out.rms_px = cv::stereoCalibrate(object, left, right, K1, D1, K2, D2, image_size, R, T, E, F,
                                     cv::CALIB_USE_INTRINSIC_GUESS | flags, term);
  } catch (const cv::Exception& e) {
    return "stereo: OpenCV calibration failed: " + e.msg;
  }
  if (!std::isfinite(out.rms_px)) return std::string("stereo: calibration did not converge");
  out.left = pinhole(K1, D1, image_size);
  out.right = pinhole(K2, D2, image_size);
  // stereoCalibrate's (R, T) maps left coordinates to right ones: right_T_left.
  Eigen::Matrix3d R_e;
  Eigen::Vector3d T_e;
  cv::cv2eigen(R, R_e);
  cv::cv2eigen(T, T_e);
  geometry::Pose right_T_left = geometry::Pose::Identity();
  right_T_left.linear() = R_e;
  right_T_left.translation() = T_e;
  out.left_T_right = right_T_left.inverse();
  out.baseline_m = out.left_T_right.translation().norm();
  return out;
}

}  // namespace vireo::calibrate
