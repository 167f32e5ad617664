/// @file
/// Seeding the tracker's features: corners inside a box (cv::goodFeaturesToTrack) that are good in
/// absolute terms too (goodFeaturesToTrack's quality is relative to the best corner, so a flat box
/// of sensor noise would still yield corners).
#pragma once

#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

namespace vireo::tracking {

struct FeatureParams {
  int max_features = 100;
  double quality = 0.01;
  double min_distance_px = 4;
  double min_eigen = 2e-4;  ///< absolute minimum eigenvalue (cv::cornerMinEigenVal, block 3)
};

/// Scratch buffers kept by the caller.
struct FeatureScratch {
  cv::Mat eigen, mask;
  std::vector<cv::Point2f> corners;
};

/// Appends to `points` (image coordinates) up to `max_features - points.size()` good corners
/// inside `box` (clipped to the image), at least min_distance_px from the points already there.
/// Returns how many were added.
int seed_features(const cv::Mat& grey, const cv::Rect& box, const FeatureParams& p,
                  std::vector<cv::Point2f>& points, FeatureScratch& scratch);

}  // namespace vireo::tracking
