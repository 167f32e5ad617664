/// @file
/// Rigid alignment of 3D point sets: the least-squares rigid fit by SVD (Arun/Horn through
/// Eigen::umeyama, no scale), a RANSAC wrapper for matched pairs with outliers, a k-d tree for
/// closest points (nanoflann), and ICP (closest points -> rigid fit -> repeat until the update
/// is small). All poses are `dst_T_src`: dst ~ dst_T_src * src.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace vireo::stereo {

using Points = std::vector<Eigen::Vector3d>;
using Pairs = std::vector<std::pair<int, int>>;  ///< (src index, dst index)

/// Least-squares rigid transform over the pairs; nullopt with fewer than 3 pairs or when they
/// are collinear (rotation undetermined).
std::optional<Eigen::Isometry3d> rigid_fit(const Points& src, const Points& dst,
                                           const Pairs& pairs);

struct RansacRigidConfig {
  int iterations = 100;
  double inlier_tol_m = 0.05;
  std::uint64_t seed = 1;
};

struct RigidEstimate {
  bool valid = false;
  Eigen::Isometry3d dst_T_src = Eigen::Isometry3d::Identity();
  int inliers = 0;
  double rms_m = 0;  ///< of the inliers
};

/// RANSAC over 3-pair samples, then the least-squares fit on the inliers (twice). `inlier` gets a
/// flag per pair.
RigidEstimate ransac_rigid(const Points& src, const Points& dst, const Pairs& pairs,
                           const RansacRigidConfig& config, std::vector<unsigned char>& inlier);

/// A static 3D k-d tree over a point set (which must outlive it and not change): nanoflann's
/// KDTreeSingleIndexAdaptor, searched for the nearest point that passes a filter.
class KdTree {
 public:
  KdTree();
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;

  void build(const Points& points);
  /// Index of the nearest point within `max_dist` of `q` (and its squared distance), or -1.
  /// With `accept`, only points for which accept(index) is true are considered.
  int nearest(const Eigen::Vector3d& q, double max_dist, double* dist2 = nullptr,
              const std::function<bool(int)>& accept = {}) const;
  std::size_t size() const;

 private:
  struct Index;  // nanoflann stays out of this header
  std::unique_ptr<Index> index_;
};

struct IcpConfig {
  int max_iterations = 20;
  double max_pair_distance_m = 0.1;  ///< closest points farther apart are not paired
  double stop_translation_m = 1e-5;  ///< stop when an update moves less than this ...
  double stop_rotation_rad = 1e-5;   ///< ... and turns less than this
  int min_pairs = 6;
};

struct IcpResult {
  bool valid = false;
  Eigen::Isometry3d dst_T_src = Eigen::Isometry3d::Identity();
  int iterations = 0;
  int pairs = 0;
  double rms_m = 0;
  bool converged = false;  ///< stopped by the update criterion, not the iteration cap
};

/// ICP from `init`: each src point, moved by the current estimate, is paired with its closest dst
/// point (the tree is over `dst`) within max_pair_distance_m — and, with `accept`, only if
/// accept(src, dst) — then the rigid fit of the pairs replaces the estimate. `pairs` is scratch.
IcpResult icp(const Points& src, const Points& dst, const KdTree& dst_tree,
              const Eigen::Isometry3d& init, const IcpConfig& config, Pairs& pairs,
              const std::function<bool(int, int)>& accept = {});

}  // namespace vireo::stereo
