#include "tracking/features.h"

#include <opencv2/imgproc.hpp>

namespace vireo::tracking {

int seed_features(const cv::Mat& grey, const cv::Rect& box_in, const FeatureParams& p,
                  std::vector<cv::Point2f>& points, FeatureScratch& s) {
  const cv::Rect box = box_in & cv::Rect(0, 0, grey.cols, grey.rows);
  const int want = p.max_features - static_cast<int>(points.size());
  if (want <= 0 || box.width < 3 || box.height < 3) return 0;
  const cv::Mat roi = grey(box);

  s.mask.create(roi.size(), CV_8UC1);
  s.mask.setTo(255);
  for (const auto& q : points) {
    cv::circle(s.mask, cv::Point(cvRound(q.x - box.x), cvRound(q.y - box.y)),
               cvRound(p.min_distance_px), cv::Scalar(0), cv::FILLED);
  }
  cv::goodFeaturesToTrack(roi, s.corners, want, p.quality, p.min_distance_px, s.mask, 3);
  if (s.corners.empty()) return 0;
  cv::cornerMinEigenVal(roi, s.eigen, 3);

  int added = 0;
  for (const auto& c : s.corners) {
    if (s.eigen.at<float>(cvRound(c.y), cvRound(c.x)) < p.min_eigen) continue;
    points.emplace_back(c.x + box.x, c.y + box.y);
    ++added;
  }
  return added;
}

}  // namespace vireo::tracking
