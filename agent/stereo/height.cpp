#include "stereo/height.h"

#include <cmath>
#include <sstream>

namespace vireo::stereo {

StereoHeight::StereoHeight(StereoRig rig, HeightConfig config)
    : rig_(std::move(rig)), config_(config) {}

HeightEstimate StereoHeight::estimate(const cv::Mat& left, const cv::Mat& right) {
  HeightEstimate e;
  matches_.clear();
  points_.clear();
  inlier_.clear();
  left_.px.clear();
  right_.px.clear();
  const int w = rig_.camera.width, h = rig_.camera.height;
  for (const cv::Mat* m : {&left, &right}) {
    if (m->empty()) {
      e.reason = std::string("stereo: no ") + (m == &left ? "left" : "right") + " image";
      return e;
    }
    if (m->cols != w || m->rows != h || m->depth() != CV_8U ||
        (m->channels() != 1 && m->channels() != 3)) {
      std::ostringstream r;
      r << "stereo: " << (m == &left ? "left" : "right") << " image " << m->cols << "x" << m->rows
        << "x" << m->channels() << ", need " << w << "x" << h << " 8-bit grey or BGR";
      e.reason = r.str();
      return e;
    }
  }
  rig_.rectify(left, right, grey_left_, grey_right_);
  detect_features(grey_left_, config_.corners, left_, corner_scratch_);
  detect_features(grey_right_, config_.corners, right_, corner_scratch_);
  e.corners_left = static_cast<int>(left_.size());
  e.corners_right = static_cast<int>(right_.size());
  match_stereo(left_, right_, grey_left_, grey_right_, config_.match,
               config_.corners.min_patch_sigma, scratch_, matches_);
  e.matched = static_cast<int>(matches_.size());

  const camera::PinholeCamera& c = rig_.camera;
  const double fb = rig_.fb();
  uvd_.resize(matches_.size());
  points_.resize(matches_.size());
  for (std::size_t i = 0; i < matches_.size(); ++i) {
    const auto& m = matches_[i];
    uvd_[i] = {m.u_px, m.v_px, m.disparity_px};
    const double z = fb / m.disparity_px;
    points_[i] = {(m.u_px - c.cu) * z / c.fu, (m.v_px - c.cv) * z / c.fv, z};
  }
  if (e.matched < config_.plane.min_inliers) {
    std::ostringstream r;
    r << "stereo: " << e.matched << " matches (" << e.corners_left << "/" << e.corners_right
      << " corners), need " << config_.plane.min_inliers;
    e.reason = r.str();
    inlier_.assign(matches_.size(), 0);
    return e;
  }
  const PlaneFit fit = fit_plane(uvd_, c, rig_.baseline_m, config_.plane, inlier_);
  e.inliers = fit.inliers;
  e.residual_px = fit.residual_px;
  if (!fit.valid) {
    e.reason = "stereo: " + fit.reason;
    return e;
  }
  plane_ = fit.metric;
  double ss = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!inlier_[i]) continue;
    const double r = plane_.normal.dot(points_[i]) - plane_.distance_m;
    ss += r * r;
  }
  e.residual_m = std::sqrt(ss / std::max(1, fit.inliers));
  e.height_m = plane_.distance_m;
  e.normal_left = plane_.normal;
  e.normal_body = rig_.body_T_left.linear() * plane_.normal;
  // The body origin in the left frame; the plane's normal points away from the camera.
  const Eigen::Vector3d body_in_left = rig_.body_T_left.inverse().translation();
  e.body_height_m = plane_.distance_m - plane_.normal.dot(body_in_left);
  e.valid = true;
  return e;
}

}  // namespace vireo::stereo
