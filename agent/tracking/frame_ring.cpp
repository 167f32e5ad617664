#include "tracking/frame_ring.h"

#include <cassert>
#include <cstdlib>

#include <opencv2/imgproc.hpp>

namespace vireo::tracking {

FrameRing::FrameRing(std::size_t capacity) : slots_(capacity) {
  assert(capacity >= 1);
}

void FrameRing::push(const cv::Mat& image, std::int64_t stamp_ns, std::uint64_t frame_id) {
  assert(!image.empty());
  assert(image.type() == CV_8UC1 || image.type() == CV_8UC3);
  assert(empty() || (stamp_ns >= newest().stamp_ns && frame_id > newest().frame_id));
  std::size_t slot;
  if (size_ < slots_.size()) {
    slot = (head_ + size_) % slots_.size();
    ++size_;
  } else {
    slot = head_;
    head_ = (head_ + 1) % slots_.size();
  }
  RingFrame& f = slots_[slot];
  // copyTo/cvtColor reuse the slot's buffer when the size matches.
  if (image.type() == CV_8UC3) {
    cv::cvtColor(image, f.grey, cv::COLOR_BGR2GRAY);
  } else {
    image.copyTo(f.grey);
  }
  f.stamp_ns = stamp_ns;
  f.frame_id = frame_id;
}

const RingFrame& FrameRing::at(std::size_t i) const {
  assert(i < size_);
  return slots_[(head_ + i) % slots_.size()];
}

std::optional<std::size_t> FrameRing::find_id(std::uint64_t frame_id) const {
  for (std::size_t i = 0; i < size_; ++i) {
    if (at(i).frame_id == frame_id) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> FrameRing::find_stamp(std::int64_t stamp_ns,
                                                 std::int64_t tolerance_ns) const {
  std::optional<std::size_t> best;
  std::int64_t best_d = 0;
  for (std::size_t i = 0; i < size_; ++i) {
    const std::int64_t d = std::llabs(at(i).stamp_ns - stamp_ns);
    if (d <= tolerance_ns && (!best || d < best_d)) {
      best = i;
      best_d = d;
    }
  }
  return best;
}

}  // namespace vireo::tracking
