#include "stereo/rig.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <sstream>

namespace vireo::stereo {

namespace {

std::string check_camera(const sensor::CameraInfo& c, const char* side) {
  std::ostringstream e;
  e << "stereo: " << side << " camera '" << c.name << "' ";
  if (c.model != sensor::CameraInfo::Model::pinhole) return e.str() + "camera_model is not pinhole";
  if (c.intrinsics.size() != 4) return e.str() + "intrinsics: need [fu, fv, cu, cv]";
  if (!(c.intrinsics[0] > 0 && c.intrinsics[1] > 0)) return e.str() + "intrinsics: fu, fv <= 0";
  if (c.width <= 0 || c.height <= 0) return e.str() + "resolution: not set";
  if (c.distortion_coefficients.size() != 4)
    return e.str() + "distortion_coefficients: need [k1, k2, p1, p2]";
  return {};
}

cv::Mat camera_matrix(const camera::PinholeCamera& c) {
  return (cv::Mat_<double>(3, 3) << c.fu, 0, c.cu, 0, c.fv, c.cv, 0, 0, 1);
}

cv::Mat distortion(const camera::PinholeCamera& c) {
  return (cv::Mat_<double>(1, 4) << c.k1, c.k2, c.p1, c.p2);
}

bool same_intrinsics(const camera::PinholeCamera& a, const camera::PinholeCamera& b) {
  const double tol = 1e-6 * std::max(1.0, std::abs(a.fu));
  return std::abs(a.fu - b.fu) < tol && std::abs(a.fv - b.fv) < tol &&
         std::abs(a.cu - b.cu) < tol && std::abs(a.cv - b.cv) < tol;
}

}  // namespace

base::Result<StereoRig, std::string> make_rig(const sensor::CameraInfo& left,
                                              const sensor::CameraInfo& right) {
  if (auto e = check_camera(left, "left"); !e.empty()) return e;
  if (auto e = check_camera(right, "right"); !e.empty()) return e;
  if (left.width != right.width || left.height != right.height) {
    std::ostringstream e;
    e << "stereo: resolution " << right.width << "x" << right.height << " of '" << right.name
      << "' differs from " << left.width << "x" << left.height << " of '" << left.name << "'";
    return e.str();
  }
  StereoRig rig;
  rig.left_T_right = left.body_T_sensor.inverse() * right.body_T_sensor;
  rig.baseline_m = rig.left_T_right.translation().norm();
  if (!(rig.baseline_m > 1e-3)) {
    std::ostringstream e;
    e << "stereo: baseline (|translation between the two T_BS|) is " << rig.baseline_m
      << " m, need > 1 mm";
    return e.str();
  }
  const camera::PinholeCamera cl = left.pinhole(), cr = right.pinhole();
  const geometry::Vec3 t = rig.left_T_right.translation();
  const double angle_rad = Eigen::AngleAxisd(rig.left_T_right.linear()).angle();
  const bool rectified = same_intrinsics(cl, cr) && !cl.has_distortion() && !cr.has_distortion() &&
                         angle_rad < 1e-4 && std::hypot(t.y(), t.z()) < 1e-3 * rig.baseline_m;
  if (rectified) {
    if (t.x() <= 0)
      return std::string("stereo: T_BS puts '") + right.name + "' left of '" + left.name +
             "' (need the right camera at +x of the left one)";
    rig.camera = cl;
    rig.body_T_left = left.body_T_sensor;
    return rig;
  }

  // Bouguet rectification; OpenCV wants right_T_left.
  const geometry::Pose right_T_left = rig.left_T_right.inverse();
  cv::Mat R, T, R1, R2, P1, P2, Q;
  cv::eigen2cv(geometry::Mat3(right_T_left.linear()), R);
  cv::eigen2cv(geometry::Vec3(right_T_left.translation()), T);
  const cv::Size size(cl.width, cl.height);
  cv::stereoRectify(camera_matrix(cl), distortion(cl), camera_matrix(cr), distortion(cr), size, R,
                    T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0, size);
  const double tx = P2.at<double>(0, 3) / P2.at<double>(0, 0);  // -baseline when right is +x
  if (tx >= 0)
    return std::string("stereo: after rectification '") + right.name + "' is left of '" +
           left.name + "' (swap the cameras)";
  if (std::abs(P2.at<double>(1, 3)) > 1e-9)
    return std::string("stereo: the baseline is vertical; rectification needs it horizontal");
  rig.needs_rectification = true;
  rig.camera.width = cl.width;
  rig.camera.height = cl.height;
  rig.camera.fu = P1.at<double>(0, 0);
  rig.camera.fv = P1.at<double>(1, 1);
  rig.camera.cu = P1.at<double>(0, 2);
  rig.camera.cv = P1.at<double>(1, 2);
  rig.baseline_m = -tx;
  geometry::Mat3 rect_R_left;
  cv::cv2eigen(R1, rect_R_left);
  rig.body_T_left = left.body_T_sensor;
  rig.body_T_left.rotate(rect_R_left.transpose());
  cv::initUndistortRectifyMap(camera_matrix(cl), distortion(cl), R1, P1, size, CV_32FC1,
                              rig.map_left_x, rig.map_left_y);
  cv::initUndistortRectifyMap(camera_matrix(cr), distortion(cr), R2, P2, size, CV_32FC1,
                              rig.map_right_x, rig.map_right_y);
  return rig;
}

void StereoRig::rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat& out_left,
                        cv::Mat& out_right) const {
  auto one = [&](const cv::Mat& in, const cv::Mat& mx, const cv::Mat& my, cv::Mat& out) {
    if (!needs_rectification) {
      if (in.channels() == 1) {
        in.copyTo(out);
      } else {
        cv::cvtColor(in, out, cv::COLOR_BGR2GRAY);
      }
      return;
    }
    cv::Mat grey;
    if (in.channels() == 1) {
      grey = in;
    } else {
      cv::cvtColor(in, grey, cv::COLOR_BGR2GRAY);
    }
    cv::remap(grey, out, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
  };
  one(left, map_left_x, map_left_y, out_left);
  one(right, map_right_x, map_right_y, out_right);
}

}  // namespace vireo::stereo
