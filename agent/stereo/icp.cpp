#include "stereo/icp.h"

#include <nanoflann.hpp>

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

namespace {

/// nanoflann's view of a Points vector.
struct PointsAdaptor {
  const Points* points = nullptr;
  std::size_t kdtree_get_point_count() const { return points ? points->size() : 0; }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;  // nanoflann computes it
  }
};

/// The nearest point that passes `accept`, closer than the initial bound: nanoflann prunes with
/// worstDist(), which is the best distance so far.
struct NearestAccepted {
  double best_d2;
  int best = -1;
  const std::function<bool(int)>& accept;
  double worstDist() const { return best_d2; }
  bool addPoint(double d2, std::uint32_t i) {
    if (d2 < best_d2 && (!accept || accept(static_cast<int>(i)))) {
      best_d2 = d2;
      best = static_cast<int>(i);
    }
    return true;  // keep searching
  }
  bool full() const { return true; }
};

}  // namespace

struct KdTree::Index {
  using Tree =
      nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>,
                                          PointsAdaptor, 3, std::uint32_t>;
  PointsAdaptor adaptor;
  // Leaves of 8 points, as the tree this replaced; the index is built in the constructor.
  Tree tree{3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(8)};
  explicit Index(const Points& points) : adaptor{&points} {}
};

KdTree::KdTree() = default;
KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

void KdTree::build(const Points& points) {
  index_ = std::make_unique<Index>(points);
}

std::size_t KdTree::size() const {
  return index_ ? index_->adaptor.kdtree_get_point_count() : 0;
}

int KdTree::nearest(const Eigen::Vector3d& q, double max_dist, double* dist2,
                    const std::function<bool(int)>& accept) const {
  if (size() == 0) return -1;
  NearestAccepted result{max_dist * max_dist, -1, accept};
  index_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  if (dist2 && result.best >= 0) *dist2 = result.best_d2;
  return result.best;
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
