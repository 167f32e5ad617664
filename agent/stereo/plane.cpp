#include "stereo/plane.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "stereo/ransac_rng.h"

namespace vireo::stereo {

namespace {

bool solve3(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r,
            DisparityPlane& out) {
  Eigen::Matrix3d A;
  A << p.x(), p.y(), 1, q.x(), q.y(), 1, r.x(), r.y(), 1;
  // Reject nearly collinear samples (their plane is ill-defined): twice the triangle area, px^2.
  if (std::abs(A.determinant()) < 25.0) return false;
  const Eigen::Vector3d abc = A.partialPivLu().solve(Eigen::Vector3d(p.z(), q.z(), r.z()));
  out = {abc.x(), abc.y(), abc.z()};
  return true;
}

/// Least squares over the flagged points; false when they are degenerate.
bool refit(const std::vector<Eigen::Vector3d>& uvd, const std::vector<unsigned char>& in,
           DisparityPlane& out) {
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  int n = 0;
  for (std::size_t i = 0; i < uvd.size(); ++i) {
    if (!in[i]) continue;
    const Eigen::Vector3d row(uvd[i].x(), uvd[i].y(), 1);
    AtA += row * row.transpose();
    Atb += row * uvd[i].z();
    ++n;
  }
  if (n < 3) return false;
  Eigen::LDLT<Eigen::Matrix3d> ldlt(AtA);
  if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-12) return false;
  const Eigen::Vector3d abc = ldlt.solve(Atb);
  out = {abc.x(), abc.y(), abc.z()};
  return true;
}

int flag_inliers(const std::vector<Eigen::Vector3d>& uvd, const DisparityPlane& p, double tol,
                 std::vector<unsigned char>& in) {
  int n = 0;
  for (std::size_t i = 0; i < uvd.size(); ++i) {
    in[i] = std::abs(uvd[i].z() - p.at(uvd[i].x(), uvd[i].y())) <= tol;
    n += in[i];
  }
  return n;
}

}  // namespace

MetricPlane metric_plane(const DisparityPlane& p, const camera::PinholeCamera& c, double b) {
  // d = fu b / Z and Z = h / (n . m) with m = ((u - cu)/fu, (v - cv)/fv, 1), so
  // d = (fu b / h) (n.m): w = (a fu, b fv, c + a cu + b cv) = (fu b / h) n.
  const Eigen::Vector3d w(p.a * c.fu, p.b * c.fv, p.c + p.a * c.cu + p.b * c.cv);
  MetricPlane m;
  const double k = w.norm();
  m.normal = w / k;
  m.distance_m = c.fu * b / k;
  return m;
}

DisparityPlane disparity_plane(const MetricPlane& p, const camera::PinholeCamera& c, double b) {
  const Eigen::Vector3d w = p.normal * (c.fu * b / p.distance_m);
  DisparityPlane d;
  d.a = w.x() / c.fu;
  d.b = w.y() / c.fv;
  d.c = w.z() - d.a * c.cu - d.b * c.cv;
  return d;
}

PlaneFit fit_plane(const std::vector<Eigen::Vector3d>& uvd, const camera::PinholeCamera& camera,
                   double baseline_m, const PlaneConfig& cfg, std::vector<unsigned char>& inlier) {
  PlaneFit fit;
  const int n = static_cast<int>(uvd.size());
  inlier.assign(uvd.size(), 0);
  if (n < cfg.min_inliers) {
    std::ostringstream e;
    e << "plane: " << n << " stereo points, need " << cfg.min_inliers;
    fit.reason = e.str();
    return fit;
  }
  RansacRng rng(cfg.seed);
  int best = -1;
  DisparityPlane best_plane;
  for (int it = 0; it < cfg.ransac_iterations; ++it) {
    const int i = rng.below(n), j = rng.below(n), k = rng.below(n);
    if (i == j || j == k || i == k) continue;
    DisparityPlane p;
    if (!solve3(uvd[i], uvd[j], uvd[k], p)) continue;
    int count = 0;
    for (const auto& q : uvd) count += std::abs(q.z() - p.at(q.x(), q.y())) <= cfg.inlier_tol_px;
    if (count > best) {
      best = count;
      best_plane = p;
    }
  }
  if (best < 3) {
    fit.reason = "plane: no non-degenerate sample (points collinear?)";
    return fit;
  }
  // Two refits: the first moves the plane off the sample's noise, the second settles the set.
  DisparityPlane plane = best_plane;
  int count = flag_inliers(uvd, plane, cfg.inlier_tol_px, inlier);
  for (int round = 0; round < 2; ++round) {
    if (!refit(uvd, inlier, plane)) break;
    count = flag_inliers(uvd, plane, cfg.inlier_tol_px, inlier);
  }
  double ss = 0;
  for (int i = 0; i < n; ++i) {
    if (!inlier[i]) continue;
    const double r = uvd[i].z() - plane.at(uvd[i].x(), uvd[i].y());
    ss += r * r;
  }
  fit.disparity = plane;
  fit.inliers = count;
  fit.residual_px = count > 0 ? std::sqrt(ss / count) : 0;
  std::ostringstream e;
  if (count < cfg.min_inliers) {
    e << "plane: " << count << " inliers of " << n << ", need " << cfg.min_inliers;
  } else if (count < cfg.min_inlier_fraction * n) {
    e << "plane: " << count << " inliers of " << n << " (" << (100 * count / n) << " %), need "
      << static_cast<int>(100 * cfg.min_inlier_fraction) << " %";
  } else {
    const Eigen::Vector3d w(plane.a * camera.fu, plane.b * camera.fv,
                            plane.c + plane.a * camera.cu + plane.b * camera.cv);
    if (!(w.norm() > 0) || !std::isfinite(w.norm())) {
      e << "plane: zero disparity field (at infinity)";
    } else {
      fit.metric = metric_plane(plane, camera, baseline_m);
      const double tilt = std::acos(std::clamp(fit.metric.normal.z(), -1.0, 1.0));
      if (tilt > cfg.max_tilt_rad)
        e << "plane: tilted " << tilt * 57.29577951308232 << " deg from the optical axis, max "
          << cfg.max_tilt_rad * 57.29577951308232;
    }
  }
  fit.reason = e.str();
  fit.valid = fit.reason.empty();
  return fit;
}

}  // namespace vireo::stereo
