// Rigid fits: the k-d tree against brute force, RANSAC + SVD on matched pairs with noise and
// outliers, and ICP recovering known motions without correspondences on a non-planar cloud.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stereo/icp.h"

namespace vireo::stereo {
namespace {

Eigen::Isometry3d motion(double yaw, double pitch, double roll, Eigen::Vector3d t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
  T.pretranslate(t);
  return T;
}

/// Ground-like but not flat: a bumpy surface 5 m below, 4 x 3 m.
Points bumpy_cloud(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(-2, 2), y(-1.5, 1.5);
  Points p;
  for (int i = 0; i < n; ++i) {
    const double a = x(rng), b = y(rng);
    p.emplace_back(a, b, 5 + 0.3 * std::sin(2 * a) * std::cos(3 * b));
  }
  return p;
}

double angle(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

TEST(KdTree, NearestAgreesWithBruteForce) {
  const Points p = bumpy_cloud(500, 1);
  KdTree tree;
  tree.build(p);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> q(-2.5, 2.5);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d x(q(rng), q(rng), 5 + 0.2 * q(rng));
    int best = -1;
    double bd = 1e9;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if ((p[i] - x).squaredNorm() < bd) {
        bd = (p[i] - x).squaredNorm();
        best = static_cast<int>(i);
      }
    }
    double d2 = 0;
    EXPECT_EQ(tree.nearest(x, 10, &d2), best);
    EXPECT_DOUBLE_EQ(d2, bd);
    EXPECT_EQ(tree.nearest(x, std::sqrt(bd) * 0.99), -1);  // none inside a smaller radius
  }
}

TEST(RigidFit, RansacRecoversMotionWithNoiseAndOutliers) {
  const Points src = bumpy_cloud(200, 3);
  const Eigen::Isometry3d T = motion(0.2, 0.03, -0.05, {0.15, -0.08, 0.05});
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0, 0.005);
  std::uniform_real_distribution<double> wild(-1, 1);
  Points dst;
  Pairs pairs;
  for (std::size_t i = 0; i < src.size(); ++i) {
    Eigen::Vector3d q = T * src[i] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    if (i % 4 == 0) q += Eigen::Vector3d(wild(rng), wild(rng), wild(rng));  // 25 % outliers
    dst.push_back(q);
    pairs.emplace_back(static_cast<int>(i), static_cast<int>(i));
  }
  RansacRigidConfig c;
  c.inlier_tol_m = 0.03;
  std::vector<unsigned char> in;
  const RigidEstimate e = ransac_rigid(src, dst, pairs, c, in);
  ASSERT_TRUE(e.valid);
  EXPECT_GE(e.inliers, 148);
  EXPECT_LE(e.inliers, 155);  // a few wild points land within the tolerance by chance
  EXPECT_LT((e.dst_T_src.translation() - T.translation()).norm(), 0.003);
  EXPECT_LT(angle(e.dst_T_src, T), 1e-3);
  EXPECT_NEAR(e.rms_m, 0.005 * std::sqrt(3.0), 0.002);
  // Without RANSAC the outliers pull the plain fit off.
  const auto plain = rigid_fit(src, dst, pairs);
  ASSERT_TRUE(plain.has_value());
  EXPECT_GT((plain->translation() - T.translation()).norm(), 0.01);
}

TEST(RigidFit, CollinearPointsHaveNoRotation) {
  Points a{{0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {3, 0, 1}};
  Pairs p{{0, 0}, {1, 1}, {2, 2}, {3, 3}};
  EXPECT_FALSE(rigid_fit(a, a, p).has_value());
}

TEST(Icp, RecoversKnownMotionsFromClosestPoints) {
  const Points src = bumpy_cloud(400, 5);
  std::mt19937 rng(6);
  std::normal_distribution<double> noise(0, 0.003);
  for (const auto& T :
       {motion(0.05, 0, 0, {0.05, 0.02, 0}), motion(-0.08, 0.02, 0.01, {-0.04, 0.06, 0.03}),
        motion(0.1, -0.03, 0.02, {0.08, -0.05, -0.04})}) {
    Points dst;
    for (const auto& p : src) dst.push_back(T * p + Eigen::Vector3d(noise(rng), noise(rng), 0));
    for (int i = 0; i < 40; ++i) dst.emplace_back(0.1 * i - 2, 0.07 * i - 1.4, 4);  // clutter
    KdTree tree;
    tree.build(dst);
    IcpConfig c;
    c.max_iterations = 60;
    c.max_pair_distance_m = 0.3;
    Pairs scratch;
    const IcpResult r = icp(src, dst, tree, Eigen::Isometry3d::Identity(), c, scratch);
    ASSERT_TRUE(r.valid);
    EXPECT_TRUE(r.converged);
    EXPECT_LT((r.dst_T_src.translation() - T.translation()).norm(), 0.005);
    EXPECT_LT(angle(r.dst_T_src, T), 2e-3);
  }
}

TEST(Icp, FlatGroundIsDegenerateAlongThePlane) {
  // Why the odometry starts from feature correspondences: on a plane, closest points cannot see
  // a slide along it (dense sampling: every point has a neighbour after any small slide).
  Points src;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 30; ++j) src.emplace_back(0.1 * i - 2, 0.1 * j - 1.5, 5);
  const Eigen::Isometry3d T = motion(0, 0, 0, {0.12, 0.0, 0});
  Points dst;
  for (const auto& p : src) dst.push_back(T * p);
  KdTree tree;
  tree.build(dst);
  IcpConfig c;
  c.max_pair_distance_m = 0.3;
  Pairs scratch;
  const IcpResult r = icp(src, dst, tree, Eigen::Isometry3d::Identity(), c, scratch);
  ASSERT_TRUE(r.valid);
  // It settles on the nearest lattice alignment (0.1 m), not the true 0.12 m.
  EXPECT_GT(std::abs(r.dst_T_src.translation().x() - 0.12), 0.015);
}

}  // namespace
}  // namespace vireo::stereo
