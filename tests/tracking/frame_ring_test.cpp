// FrameRing: order, overwrite of the oldest frame, look-up by id and stamp, grey conversion and
// buffer reuse once warm.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "tracking/frame_ring.h"

namespace vireo::tracking {
namespace {

cv::Mat grey_of(int value) {
  return cv::Mat(48, 64, CV_8UC1, cv::Scalar(value));
}

TEST(FrameRing, KeepsTheNewestFramesInOrder) {
  FrameRing ring(3);
  EXPECT_TRUE(ring.empty());
  for (int i = 0; i < 5; ++i) ring.push(grey_of(10 * i), 1000 * i, 100 + i);
  ASSERT_EQ(ring.size(), 3u);
  EXPECT_EQ(ring.oldest().frame_id, 102u);
  EXPECT_EQ(ring.newest().frame_id, 104u);
  EXPECT_EQ(ring.at(1).stamp_ns, 3000);
  EXPECT_EQ(ring.at(1).grey.at<unsigned char>(0, 0), 30);
}

TEST(FrameRing, FindsFramesByIdAndNearestStamp) {
  FrameRing ring(4);
  for (int i = 0; i < 6; ++i) ring.push(grey_of(i), 33'333'333LL * i, i);
  EXPECT_FALSE(ring.find_id(1).has_value());  // overwritten
  ASSERT_TRUE(ring.find_id(3).has_value());
  EXPECT_EQ(*ring.find_id(3), 1u);
  ASSERT_TRUE(ring.find_stamp(33'333'333LL * 4 + 5'000'000, 10'000'000).has_value());
  EXPECT_EQ(ring.at(*ring.find_stamp(33'333'333LL * 4 + 5'000'000, 10'000'000)).frame_id, 4u);
  EXPECT_FALSE(ring.find_stamp(33'333'333LL * 4 + 15'000'000, 10'000'000).has_value());
  EXPECT_FALSE(ring.find_stamp(0, 10'000'000).has_value());  // older than the ring
}

TEST(FrameRing, ConvertsBgrToGreyAndReusesBuffersOnceFull) {
  FrameRing ring(2);
  const cv::Mat bgr(48, 64, CV_8UC3, cv::Scalar(0, 0, 255));  // pure red
  ring.push(bgr, 0, 0);
  ring.push(bgr, 1, 1);
  EXPECT_EQ(ring.newest().grey.type(), CV_8UC1);
  EXPECT_NEAR(ring.newest().grey.at<unsigned char>(0, 0), 76, 1);  // 0.299 * 255
  const unsigned char* slot0 = ring.oldest().grey.data;
  ring.push(bgr, 2, 2);  // overwrites slot 0
  EXPECT_EQ(ring.newest().grey.data, slot0);
}

}  // namespace
}  // namespace vireo::tracking
