#include "stereo/icp.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "stereo/ransac_rng.h"

namespace vireo::stereo {

namespace {

double rms(const Points& src, const Points& dst, const Pairs& pairs,
           const std::vector<unsigned char>& in, const Eigen::Isometry3d& T) {
  double ss = 0;
  int n = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!in[k]) continue;
    ss += (T * src[pairs[k].first] - dst[pairs[k].second]).squaredNorm();
    ++n;
  }
  return n ? std::sqrt(ss / n) : 0;
}

}  // namespace

std::optional<Eigen::Isometry3d> rigid_fit(const Points& src, const Points& dst,
                                           const Pairs& pairs) {
  const int n = static_cast<int>(pairs.size());
  if (n < 3) return std::nullopt;
  Eigen::Matrix3Xd a(3, n), b(3, n);
  for (int k = 0; k < n; ++k) {
    a.col(k) = src[pairs[k].first];
    b.col(k) = dst[pairs[k].second];
  }
  // Collinear or coincident points leave a rotation about their line free.
  const Eigen::Vector3d mean = a.rowwise().mean();
  const Eigen::Matrix3d cov = (a.colwise() - mean) * (a.colwise() - mean).transpose() / n;
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues();
  if (!(ev(1) > 1e-10 * std::max(1.0, ev(2)))) return std::nullopt;
  Eigen::Isometry3d T;
  T.matrix() = Eigen::umeyama(a, b, false);
  return T;
}

RigidEstimate ransac_rigid(const Points& src, const Points& dst, const Pairs& pairs,
                           const RansacRigidConfig& cfg, std::vector<unsigned char>& inlier) {
  RigidEstimate est;
  const int n = static_cast<int>(pairs.size());
  inlier.assign(pairs.size(), 0);
  if (n < 3) return est;
  RansacRng rng(cfg.seed);
  const double tol2 = cfg.inlier_tol_m * cfg.inlier_tol_m;
  int best = 0;
  Eigen::Isometry3d best_T = Eigen::Isometry3d::Identity();
  Pairs sample(3);
  for (int it = 0; it < cfg.iterations; ++it) {
    for (auto& s : sample) s = pairs[rng.below(n)];
    if (sample[0] == sample[1] || sample[1] == sample[2] || sample[0] == sample[2]) continue;
    const auto T = rigid_fit(src, dst, sample);
    if (!T) continue;
    int count = 0;
    for (const auto& p : pairs) count += (*T * src[p.first] - dst[p.second]).squaredNorm() <= tol2;
    if (count > best) {
      best = count;
      best_T = *T;
    }
  }
  if (best < 3) return est;
  Eigen::Isometry3d T = best_T;
  Pairs in_pairs;
  in_pairs.reserve(pairs.size());
  for (int round = 0; round < 2; ++round) {
    in_pairs.clear();
    for (int k = 0; k < n; ++k) {
      inlier[k] = (T * src[pairs[k].first] - dst[pairs[k].second]).squaredNorm() <= tol2;
      if (inlier[k]) in_pairs.push_back(pairs[k]);
    }
    const auto refit = rigid_fit(src, dst, in_pairs);
    if (!refit) break;
    T = *refit;
  }
  est.inliers = 0;
  for (int k = 0; k < n; ++k) {
    inlier[k] = (T * src[pairs[k].first] - dst[pairs[k].second]).squaredNorm() <= tol2;
    est.inliers += inlier[k];
  }
  est.valid = est.inliers >= 3;
  est.dst_T_src = T;
  est.rms_m = rms(src, dst, pairs, inlier, T);
  return est;
}

// --- k-d tree ---------------------------------------------------------------------------------

void KdTree::build(const Points& points) {
  points_ = &points;
  index_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) index_[i] = static_cast<int>(i);
  nodes_.clear();
  nodes_.reserve(2 * points.size() / 4 + 2);
  if (!points.empty()) build(0, static_cast<int>(points.size()));
}

int KdTree::build(int lo, int hi) {
  constexpr int kLeaf = 8;
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({lo, hi, -1, 0, -1, -1});
  if (hi - lo <= kLeaf) return id;
  Eigen::Vector3d mn = Eigen::Vector3d::Constant(1e300), mx = -mn;
  for (int i = lo; i < hi; ++i) {
    mn = mn.cwiseMin((*points_)[index_[i]]);
    mx = mx.cwiseMax((*points_)[index_[i]]);
  }
  int axis;
  (mx - mn).maxCoeff(&axis);
  const int mid = (lo + hi) / 2;
  std::nth_element(index_.begin() + lo, index_.begin() + mid, index_.begin() + hi,
                   [&](int a, int b) { return (*points_)[a][axis] < (*points_)[b][axis]; });
  const double split = (*points_)[index_[mid]][axis];
  const int l = build(lo, mid);
  const int r = build(mid, hi);
  nodes_[id].axis = axis;
  nodes_[id].split = split;
  nodes_[id].left = l;
  nodes_[id].right = r;
  return id;
}

void KdTree::search(int id, const Eigen::Vector3d& q, int& best, double& best_d2,
                    const std::function<bool(int)>& accept) const {
  const Node& nd = nodes_[id];
  if (nd.axis < 0) {
    for (int i = nd.lo; i < nd.hi; ++i) {
      const int k = index_[i];
      const double d2 = ((*points_)[k] - q).squaredNorm();
      if (d2 < best_d2 && (!accept || accept(k))) {
        best_d2 = d2;
        best = k;
      }
    }
    return;
  }
  const double diff = q[nd.axis] - nd.split;
  const int near = diff < 0 ? nd.left : nd.right, far = diff < 0 ? nd.right : nd.left;
  search(near, q, best, best_d2, accept);
  if (diff * diff < best_d2) search(far, q, best, best_d2, accept);
}

int KdTree::nearest(const Eigen::Vector3d& q, double max_dist, double* dist2,
                    const std::function<bool(int)>& accept) const {
  if (nodes_.empty()) return -1;
  int best = -1;
  double best_d2 = max_dist * max_dist;
  search(0, q, best, best_d2, accept);
  if (dist2 && best >= 0) *dist2 = best_d2;
  return best;
}

// --- ICP --------------------------------------------------------------------------------------

IcpResult icp(const Points& src, const Points& dst, const KdTree& tree,
              const Eigen::Isometry3d& init, const IcpConfig& cfg, Pairs& pairs,
              const std::function<bool(int, int)>& accept) {
  IcpResult r;
  Eigen::Isometry3d T = init;
  for (r.iterations = 1; r.iterations <= cfg.max_iterations; ++r.iterations) {
    pairs.clear();
    double ss = 0;
    for (std::size_t i = 0; i < src.size(); ++i) {
      double d2 = 0;
      const int si = static_cast<int>(i);
      const int j = accept ? tree.nearest(T * src[i], cfg.max_pair_distance_m, &d2,
                                          [&](int k) { return accept(si, k); })
                           : tree.nearest(T * src[i], cfg.max_pair_distance_m, &d2);
      if (j < 0) continue;
      pairs.emplace_back(si, j);
      ss += d2;
    }
    r.pairs = static_cast<int>(pairs.size());
    if (r.pairs < cfg.min_pairs) return r;  // not valid
    const auto next = rigid_fit(src, dst, pairs);
    if (!next) return r;
    const Eigen::Isometry3d step = *next * T.inverse();
    T = *next;
    r.rms_m = std::sqrt(ss / r.pairs);
    if (step.translation().norm() < cfg.stop_translation_m &&
        Eigen::AngleAxisd(step.linear()).angle() < cfg.stop_rotation_rad) {
      r.converged = true;
      break;
    }
  }
  r.iterations = std::min(r.iterations, cfg.max_iterations);
  r.valid = true;
  r.dst_T_src = T;
  return r;
}

}  // namespace vireo::stereo
