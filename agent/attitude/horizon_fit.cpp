#include "attitude/horizon_fit.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace vireo::attitude {

namespace {

// Total least squares plane over the flagged points; false when degenerate.
bool tls(const std::vector<Eigen::Vector3d>& p, const std::vector<std::uint8_t>& use,
         bool with_offset, Eigen::Vector3d& n, double& d) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  int k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (use[i]) {
      c += p[i];
      ++k;
    }
  }
  if (k < 3) return false;
  c /= k;
  if (!with_offset) c.setZero();
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (use[i]) s += (p[i] - c) * (p[i] - c).transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(s);
  if (es.info() != Eigen::Success) return false;
  // A real arc has one small and two large spreads; a point blob or a line does not.
  if (es.eigenvalues()(1) < 1e-6 * k) return false;
  n = es.eigenvectors().col(0);
  if (n.z() < 0) n = -n;
  d = n.dot(c);
  return std::isfinite(d) && n.allFinite();
}

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

PlaneFit fit_horizon_plane(const std::vector<Eigen::Vector3d>& p, const PlaneFitConfig& cfg) {
  PlaneFit out;
  const int n_pts = static_cast<int>(p.size());
  if (n_pts < 3) {
    out.reason = "plane: " + std::to_string(n_pts) + " points, need 3";
    return out;
  }
  // RANSAC over great circles: the horizon is one to within the haze/hill offset.
  std::uint64_t state = cfg.seed * 0x9E3779B97F4A7C15ull + 1;
  auto next = [&state](int m) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return static_cast<int>(state % static_cast<std::uint64_t>(m));
  };
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
  int best_count = -1;
  for (int it = 0; it < cfg.ransac_iterations; ++it) {
    const int a = next(n_pts), b = next(n_pts);
    Eigen::Vector3d n = p[a].cross(p[b]);
    const double len = n.norm();
    if (len < 0.2) continue;  // too close together (or opposite) to pin a circle
    n /= len;
    int count = 0;
    for (const auto& x : p) count += std::abs(n.dot(x)) < cfg.ransac_threshold_rad;
    if (count > best_count) {
      best_count = count;
      best_n = n;
    }
  }
  out.inlier.assign(p.size(), 0);
  if (best_count < 3) {
    out.reason = "plane: no consistent great circle";
    return out;
  }
  for (int i = 0; i < n_pts; ++i)
    out.inlier[i] = std::abs(best_n.dot(p[i])) < cfg.ransac_threshold_rad;

  Eigen::Vector3d n = best_n.z() < 0 ? -best_n : best_n;
  double d = 0;
  std::vector<double> res;
  for (int it = 0; it < cfg.refine_iterations; ++it) {
    if (!tls(p, out.inlier, cfg.with_offset, n, d)) {
      out.reason = "plane: degenerate point set (all on one spot or line)";
      return out;
    }
    res.clear();
    for (int i = 0; i < n_pts; ++i) {
      if (out.inlier[i]) res.push_back(std::abs(n.dot(p[i]) - d));
    }
    const double thr = std::max(cfg.reject_floor_rad, cfg.reject_sigmas * 1.4826 * median(res));
    int changed = 0;
    for (int i = 0; i < n_pts; ++i) {
      const std::uint8_t in = std::abs(n.dot(p[i]) - d) < thr;
      changed += in != out.inlier[i];
      out.inlier[i] = in;
    }
    if (changed == 0) break;
  }
  if (!tls(p, out.inlier, cfg.with_offset, n, d)) {
    out.reason = "plane: degenerate point set (all on one spot or line)";
    return out;
  }
  double ss = 0;
  int k = 0;
  for (int i = 0; i < n_pts; ++i) {
    if (!out.inlier[i]) continue;
    const double r = n.dot(p[i]) - d;
    ss += r * r;
    ++k;
  }
  out.ok = true;
  out.normal = n;
  out.offset = d;
  out.inliers = k;
  out.rms_rad = std::sqrt(ss / std::max(1, k));
  return out;
}

geometry::EulerZyx roll_pitch_from_down(const Eigen::Vector3d& down_body) {
  const Eigen::Vector3d n = down_body.normalized();
  geometry::EulerZyx e;
  e.pitch_rad = -std::asin(std::clamp(n.x(), -1.0, 1.0));
  e.roll_rad = std::atan2(n.y(), n.z());
  return e;
}

}  // namespace vireo::attitude
