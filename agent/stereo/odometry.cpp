#include "stereo/odometry.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "geometry/frames.h"

namespace vireo::stereo {

namespace {

/// The motion `T` scaled to `ratio` of itself (constant-velocity prediction over a longer gap).
Eigen::Isometry3d scaled(const Eigen::Isometry3d& T, double ratio) {
  Eigen::AngleAxisd aa(T.linear());
  aa.angle() *= ratio;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = aa.toRotationMatrix();
  out.translation() = T.translation() * ratio;
  return out;
}

}  // namespace

StereoOdometry::StereoOdometry(StereoRig rig, OdometryConfig config)
    : height_(std::move(rig), config.height), config_(config) {
  body_T_cam_ = height_.rig().body_T_left;
  radius_ = config_.height.corners.patch_radius;
}

void StereoOdometry::reset() {
  started_ = false;
  first_T_key_ = first_T_prev_ = first_T_cur_ = velocity_ = Eigen::Isometry3d::Identity();
  velocity_dt_s_ = 0;
  lost_on_key_ = 0;
  yaw_rad_ = 0;
}

Eigen::Vector3d StereoOdometry::point_at(const View& v, double u, double vv, double z) const {
  const camera::PinholeCamera& c = height_.rig().camera;
  const Eigen::Vector3d m((u - c.cu) / c.fu, (vv - c.cv) / c.fv, 1);
  if (z > 0) return m * z;
  return m * (v.plane.distance_m / v.plane.normal.dot(m));
}

void StereoOdometry::make_view(View& v, std::int64_t stamp_ns) {
  const Features& f = height_.left_features();
  const auto& matches = height_.matches();
  const auto& inlier = height_.plane_inliers();
  const auto& tri = height_.points_left_m();
  const camera::PinholeCamera& c = height_.rig().camera;
  v.px.clear();
  v.points.clear();
  v.patches.clear();
  v.depth_z.clear();
  v.stamp_ns = stamp_ns;
  v.plane = height_.plane();
  height_.left_grey().copyTo(v.grey);
  match_of_corner_.assign(f.size(), -1);
  for (std::size_t k = 0; k < matches.size(); ++k) match_of_corner_[matches[k].left] = k;
  const int n = patch_size(f.radius);
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!f.valid[i]) continue;
    const int m = match_of_corner_[i];
    const bool on_plane = v.plane_valid && (m < 0 ? config_.plane_depth : inlier[m] != 0);
    double z;
    if (on_plane) {
      const Eigen::Vector3d ray((f.px[i].x - c.cu) / c.fu, (f.px[i].y - c.cv) / c.fv, 1);
      if (v.plane.normal.dot(ray) < 0.05) continue;  // grazing: the plane depth is unreliable
      z = 0;
    } else if (m >= 0) {
      z = tri[m].z();
    } else {
      continue;
    }
    v.px.push_back(f.px[i]);
    v.depth_z.push_back(z);
    v.points.push_back(point_at(v, f.px[i].x, f.px[i].y, z));
    v.patches.insert(v.patches.end(), f.patch(i), f.patch(i) + n);
  }
}

void StereoOdometry::match(const View& ref, const View& cur, const Eigen::Isometry3d& cur_T_ref,
                           double radius) {
  const camera::PinholeCamera& c = height_.rig().camera;
  const int n = patch_size(radius_);
  const int nr = static_cast<int>(ref.px.size()), nc = static_cast<int>(cur.px.size());
  // Grid of the current corners, cells of the search radius: candidates in 3x3 cells.
  const double cell = std::max(1.0, radius);
  const int gw = static_cast<int>(std::ceil(c.width / cell)) + 1;
  const int gh = static_cast<int>(std::ceil(c.height / cell)) + 1;
  auto cell_of = [&](double u, double v) {
    const int cx = std::clamp(static_cast<int>(u / cell), 0, gw - 1);
    const int cy = std::clamp(static_cast<int>(v / cell), 0, gh - 1);
    return cy * gw + cx;
  };
  cell_start_.assign(gw * gh + 1, 0);
  for (const auto& p : cur.px) ++cell_start_[cell_of(p.x, p.y) + 1];
  for (int k = 0; k < gw * gh; ++k) cell_start_[k + 1] += cell_start_[k];
  cell_items_.resize(nc);
  for (int j = 0; j < nc; ++j) cell_items_[cell_start_[cell_of(cur.px[j].x, cur.px[j].y)]++] = j;
  for (int k = gw * gh; k > 0; --k) cell_start_[k] = cell_start_[k - 1];
  cell_start_[0] = 0;

  best_cur_.assign(nr, -1);
  best_cur_s_.assign(nr, config_.min_zncc);
  best_ref_.assign(nc, -1);
  best_ref_s_.assign(nc, config_.min_zncc);
  const double r2 = radius * radius;
  for (int i = 0; i < nr; ++i) {
    const Eigen::Vector3d p = cur_T_ref * ref.points[i];
    if (p.z() <= 0) continue;
    const double u = c.fu * p.x() / p.z() + c.cu, v = c.fv * p.y() / p.z() + c.cv;
    if (u < -radius || v < -radius || u > c.width + radius || v > c.height + radius) continue;
    const int cx = std::clamp(static_cast<int>(u / cell), 0, gw - 1);
    const int cy = std::clamp(static_cast<int>(v / cell), 0, gh - 1);
    for (int y = std::max(0, cy - 1); y <= std::min(gh - 1, cy + 1); ++y) {
      for (int x = std::max(0, cx - 1); x <= std::min(gw - 1, cx + 1); ++x) {
        for (int k = cell_start_[y * gw + x]; k < cell_start_[y * gw + x + 1]; ++k) {
          const int j = cell_items_[k];
          const double du = cur.px[j].x - u, dv = cur.px[j].y - v;
          if (du * du + dv * dv > r2) continue;
          const float s = zncc(ref.patches.data() + i * n, cur.patches.data() + j * n, n);
          if (s > best_cur_s_[i]) {
            best_cur_s_[i] = s;
            best_cur_[i] = j;
          }
          if (s > best_ref_s_[j]) {
            best_ref_s_[j] = s;
            best_ref_[j] = i;
          }
        }
      }
    }
  }
  pairs_.clear();
  dst_.clear();
  dst_index_.clear();
  const float sigma = height_.patch_sigma();
  for (int i = 0; i < nr; ++i) {
    const int j = best_cur_[i];
    if (j < 0 || best_ref_[j] != i) continue;  // mutual best only
    // Sub-pixel position of the reference corner in the current image (parabolas in u and v).
    const float* a = ref.patches.data() + i * n;
    const int u = cvRound(cur.px[j].x), v = cvRound(cur.px[j].y);
    const auto z0 = zncc_at(a, cur.grey, u, v, radius_, sigma);
    const auto zl = zncc_at(a, cur.grey, u - 1, v, radius_, sigma);
    const auto zr = zncc_at(a, cur.grey, u + 1, v, radius_, sigma);
    const auto zu = zncc_at(a, cur.grey, u, v - 1, radius_, sigma);
    const auto zd = zncc_at(a, cur.grey, u, v + 1, radius_, sigma);
    if (!z0 || !zl || !zr || !zu || !zd) continue;
    const auto ou = parabola_peak(*zl, *z0, *zr);
    const auto ov = parabola_peak(*zu, *z0, *zd);
    if (!ou || !ov) continue;  // the peak is not at this corner: a poor match
    pairs_.emplace_back(i, static_cast<int>(dst_.size()));
    dst_.push_back(point_at(cur, u + *ou, v + *ov, cur.depth_z[j]));
    dst_index_.push_back(j);
  }
}

std::optional<Eigen::Isometry3d> StereoOdometry::shifted_prediction(
    const View& ref, const View& cur, const Eigen::Isometry3d& cur_T_ref_pred) {
  if (ref.grey.empty() || cur.grey.size() != ref.grey.size()) return std::nullopt;
  ref.grey.convertTo(shift_a_, CV_32F);
  cur.grey.convertTo(shift_b_, CV_32F);
  if (shift_window_.size() != shift_a_.size())
    cv::createHanningWindow(shift_window_, shift_a_.size(), CV_32F);
  double response = 0;
  const cv::Point2d shift = cv::phaseCorrelate(shift_a_, shift_b_, shift_window_, &response);
  if (!(response >= config_.min_shift_response)) return std::nullopt;
  // Where the prediction puts the ground point seen at the image centre of the reference.
  const camera::PinholeCamera& c = height_.rig().camera;
  const Eigen::Vector3d ray(0, 0, 1);
  const double z = ref.plane_valid && ref.plane.normal.dot(ray) > 0.05
                       ? ref.plane.distance_m / ref.plane.normal.dot(ray)
                       : (ref.points.empty() ? 0.0 : ref.points.front().z());
  if (!(z > 0)) return std::nullopt;
  const Eigen::Vector3d p = cur_T_ref_pred * Eigen::Vector3d(0, 0, z);
  if (p.z() <= 0) return std::nullopt;
  const double du_pred = c.fu * p.x() / p.z(), dv_pred = c.fv * p.y() / p.z();
  // Move the prediction (in the current camera frame, at that depth) by the difference.
  const Eigen::Vector3d delta((shift.x - du_pred) * p.z() / c.fu,
                              (shift.y - dv_pred) * p.z() / c.fv, 0);
  Eigen::Isometry3d out = cur_T_ref_pred;
  out.pretranslate(delta);
  return out;
}

StereoOdometry::Motion StereoOdometry::estimate_motion(const View& ref, const View& cur,
                                                       const Eigen::Isometry3d& cur_T_ref_pred) {
  Motion mo;
  if (ref.points.size() < 3 || cur.points.size() < 3) return mo;
  match(ref, cur, cur_T_ref_pred, config_.search_radius_px);
  if (static_cast<int>(pairs_.size()) < 2 * config_.min_inliers && config_.reseed_search) {
    // The prediction is off (a turn or a gust starting; low down the image moves fastest): search
    // again around corrected predictions before widening the window. Corrections: the whole
    // image's shift against the reference (phase correlation) and turns about the optical axis;
    // the one with the most matches wins.
    const auto shifted = shifted_prediction(ref, cur, cur_T_ref_pred);
    best_pairs_ = pairs_;
    best_dst_ = dst_;
    best_index_ = dst_index_;
    const double step = geometry::rad(config_.reseed_turn_step_deg);
    for (int t = -config_.reseed_turn_steps; t <= config_.reseed_turn_steps; ++t) {
      const Eigen::Isometry3d turn(Eigen::AngleAxisd(t * step, Eigen::Vector3d::UnitZ()));
      for (int k = 0; k < 2; ++k) {
        if (k == 0 && t == 0) continue;  // the plain prediction: searched above
        if (k == 1 && !shifted) continue;
        match(ref, cur, turn * (k == 0 ? cur_T_ref_pred : *shifted), config_.search_radius_px);
        if (pairs_.size() > best_pairs_.size()) {
          std::swap(best_pairs_, pairs_);
          std::swap(best_dst_, dst_);
          std::swap(best_index_, dst_index_);
        }
      }
    }
    std::swap(best_pairs_, pairs_);
    std::swap(best_dst_, dst_);
    std::swap(best_index_, dst_index_);
  }
  if (static_cast<int>(pairs_.size()) < 2 * config_.min_inliers)
    match(ref, cur, cur_T_ref_pred, config_.wide_search_radius_px);
  mo.matches = static_cast<int>(pairs_.size());
  if (mo.matches < config_.min_inliers) return mo;

  double z_m = cur.plane_valid ? cur.plane.distance_m : 0;
  if (!(z_m > 0)) {
    for (const auto& p : dst_) z_m += p.z();
    z_m /= dst_.size();
  }
  const double tol_m = config_.ransac_tol_px * z_m / height_.rig().camera.fu;
  RansacRigidConfig rc;
  rc.iterations = config_.ransac_iterations;
  rc.inlier_tol_m = tol_m;
  const RigidEstimate est = ransac_rigid(ref.points, dst_, pairs_, rc, inlier_);
  mo.inliers = est.inliers;
  mo.rms_m = est.rms_m;
  if (!est.valid || est.inliers < config_.min_inliers) return mo;
  mo.cur_T_ref = est.dst_T_src;
  mo.valid = true;
  if (!config_.refine_icp) return mo;

  // ICP over the whole current cloud (sub-pixel positions where matched); pairs must still look
  // alike (ZNCC), so a closest point is a candidate correspondence, not any point of the plane.
  dst_cloud_ = cur.points;
  for (std::size_t k = 0; k < dst_index_.size(); ++k) dst_cloud_[dst_index_[k]] = dst_[k];
  tree_.build(dst_cloud_);
  const int n = patch_size(radius_);
  IcpConfig ic = config_.icp;
  ic.max_pair_distance_m = tol_m;
  ic.min_pairs = config_.min_inliers;
  const IcpResult r =
      icp(ref.points, dst_cloud_, tree_, est.dst_T_src, ic, icp_pairs_, [&](int i, int j) {
        return zncc(ref.patches.data() + i * n, cur.patches.data() + j * n, n) >= config_.min_zncc;
      });
  if (r.valid) {
    mo.cur_T_ref = r.dst_T_src;
    mo.inliers = r.pairs;
    mo.rms_m = r.rms_m;
    mo.icp_iterations = r.iterations;
  }
  return mo;
}

OdometryEstimate StereoOdometry::update(const cv::Mat& left, const cv::Mat& right,
                                        std::int64_t stamp_ns) {
  OdometryEstimate e;
  e.stamp_ns = stamp_ns;
  e.height = height_.estimate(left, right);
  cur_.plane_valid = e.height.valid;
  make_view(cur_, stamp_ns);

  if (!started_) {
    if (!e.height.valid) {
      e.reason = "odometry: waiting for a first valid height (" + e.height.reason + ")";
      return output(e);
    }
    // The first frame's level heading frame: the ground normal in the body is the vertical.
    const Eigen::Vector3d n = e.height.normal_body;
    geometry::EulerZyx tilt;
    tilt.pitch_rad = -std::asin(std::clamp(n.x(), -1.0, 1.0));
    tilt.roll_rad = std::atan2(n.y(), n.z());
    level_R_body0_ = geometry::rotation_from_euler(tilt);
    started_ = true;
    first_T_key_ = first_T_prev_ = first_T_cur_ = velocity_ = Eigen::Isometry3d::Identity();
    velocity_dt_s_ = 0;
    lost_on_key_ = 0;
    yaw_rad_ = 0;
    key_ = cur_;
    key_.grey = cur_.grey.clone();  // cv::Mat copies share pixels; cur_'s buffer is reused
    std::swap(prev_, cur_);
    e.motion_valid = true;
    e.keyframe = true;
    e.valid = true;
    return output(e);
  }

  const double dt_s = (stamp_ns - prev_.stamp_ns) * 1e-9;
  const Eigen::Isometry3d prev_T_cur_pred =
      velocity_dt_s_ > 0 ? scaled(velocity_, dt_s / velocity_dt_s_) : Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d first_T_cur_pred = first_T_prev_ * prev_T_cur_pred;
  bool from_key = true;
  Motion m = estimate_motion(key_, cur_, first_T_cur_pred.inverse() * first_T_key_);
  if (!m.valid && key_.stamp_ns != prev_.stamp_ns) {
    from_key = false;
    m = estimate_motion(prev_, cur_, prev_T_cur_pred.inverse());
  }
  if (m.valid) {
    first_T_cur_ = (from_key ? first_T_key_ : first_T_prev_) * m.cur_T_ref.inverse();
  } else {
    first_T_cur_ = first_T_cur_pred;  // carried on by the last velocity; flagged not valid
  }
  velocity_ = first_T_prev_.inverse() * first_T_cur_;
  velocity_dt_s_ = dt_s;
  e.motion_valid = m.valid;
  e.motion_matches = m.matches;
  e.motion_inliers = m.inliers;
  e.motion_rms_m = m.rms_m;
  e.icp_iterations = m.icp_iterations;
  // A lost frame keeps the last good keyframe for a few frames: the next frame that matches it
  // is registered without the extrapolated pose, so a short dropout costs no drift. A longer
  // one moves the keyframe to the predicted pose (the old one no longer overlaps).
  lost_on_key_ = m.valid ? 0 : lost_on_key_ + 1;
  const bool new_key = m.valid ? !from_key || m.inliers < config_.keyframe_min_inliers
                               : lost_on_key_ > config_.max_lost_frames_on_key;
  if (new_key) {
    key_ = cur_;
    key_.grey = cur_.grey.clone();  // cv::Mat copies share pixels; cur_'s buffer is reused
    first_T_key_ = first_T_cur_;
    e.keyframe = true;
    lost_on_key_ = 0;
  }
  std::swap(prev_, cur_);
  first_T_prev_ = first_T_cur_;

  e.valid = e.height.valid && m.valid;
  if (!e.height.valid) {
    e.reason = e.height.reason;
  } else if (!m.valid) {
    std::ostringstream r;
    r << "odometry: motion lost (" << m.matches << " temporal matches, " << m.inliers
      << " inliers, need " << config_.min_inliers << ")";
    e.reason = r.str();
  }
  return output(e);
}

OdometryEstimate StereoOdometry::output(OdometryEstimate e) {
  e.height_m = e.height.valid ? e.height.height_m : 0;
  e.body_height_m = e.height.valid ? e.height.body_height_m : 0;
  if (!started_) return e;
  const Eigen::Isometry3d body0_T_body = body_T_cam_ * first_T_cur_ * body_T_cam_.inverse();
  const Eigen::Vector3d p = level_R_body0_ * body0_T_body.translation();
  const Eigen::Matrix3d level_R_body = level_R_body0_ * body0_T_body.linear();
  yaw_rad_ = geometry::unwrap_near(geometry::euler_from_rotation(level_R_body).yaw_rad, yaw_rad_);
  e.x_m = p.x();
  e.y_m = p.y();
  e.z_m = p.z();
  e.yaw_rad = yaw_rad_;
  return e;
}

}  // namespace vireo::stereo
