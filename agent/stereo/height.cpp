#include "stereo/height.h"

#include <algorithm>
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
  // Noise (issue 19): measured on both images; the pair is smoothed alike (or not at all) so the
  // left/right ZNCC compares like with like, and patches must vary by more than what is left.
  const NoiseConfig& nc = config_.noise;
  e.noise_sigma = std::max(estimate_frame_noise(grey_left_, nc, noise_scratch_),
                           estimate_frame_noise(grey_right_, nc, noise_scratch_));
  e.smoothing_kernel = smoothing_kernel_for(e.noise_sigma, nc);
  e.smoothed = e.smoothing_kernel > 0;
  double residual_sigma = e.noise_sigma;
  if (e.smoothed) {
    smooth_binomial(grey_left_, e.smoothing_kernel, smooth_scratch_);
    smooth_binomial(grey_right_, e.smoothing_kernel, smooth_scratch_);
    residual_sigma *= smoothing_noise_factor(e.smoothing_kernel);
  }
  CornerConfig corners = config_.corners;
  corners.min_patch_sigma = std::max(corners.min_patch_sigma,
                                     static_cast<float>(nc.patch_sigma_per_noise * residual_sigma));
  e.patch_sigma = patch_sigma_ = corners.min_patch_sigma;
  detect_features(grey_left_, corners, left_, corner_scratch_);
  detect_features(grey_right_, corners, right_, corner_scratch_);
  e.corners_left = static_cast<int>(left_.size());
  e.corners_right = static_cast<int>(right_.size());
  match_stereo(left_, right_, grey_left_, grey_right_, config_.match, corners.min_patch_sigma,
               scratch_, matches_);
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
