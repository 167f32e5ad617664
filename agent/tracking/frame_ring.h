/// @file
/// A short ring of recent grey frames with their stamps and frame ids, so that a template can be
/// taken from the frame the operator saw (the thumbnail is already old when the box arrives) and
/// tracked forward to the newest frame (design.md §4 "Tracking").
///
/// Slots are reused: once the ring is full, pushing a frame of the same size copies into the
/// oldest slot's buffer, so a warm ring does not allocate.
///
/// Thread-safety: none; one thread (the tracking loop) owns a FrameRing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace vireo::tracking {

struct RingFrame {
  cv::Mat grey;  ///< CV_8UC1
  std::int64_t stamp_ns = 0;
  std::uint64_t frame_id = 0;  ///< the source's frame sequence number
};

class FrameRing {
 public:
  /// Default: 45 frames, 1.5 s at 30 Hz. Precondition: capacity >= 1.
  explicit FrameRing(std::size_t capacity = 45);

  /// Stores a copy of `image` (CV_8UC1, or CV_8UC3 BGR which is converted to grey), replacing the
  /// oldest frame when full. Preconditions: non-empty image; stamps and ids increase.
  void push(const cv::Mat& image, std::int64_t stamp_ns, std::uint64_t frame_id);
  void clear() { size_ = 0; }

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return slots_.size(); }
  bool empty() const { return size_ == 0; }

  /// i = 0 is the oldest frame, size() - 1 the newest. Precondition: i < size().
  const RingFrame& at(std::size_t i) const;
  /// Precondition: !empty().
  const RingFrame& newest() const { return at(size_ - 1); }
  const RingFrame& oldest() const { return at(0); }

  /// Index of the frame with this id, or nullopt when it is not (or no longer) in the ring.
  std::optional<std::size_t> find_id(std::uint64_t frame_id) const;
  /// Index of the frame whose stamp is nearest `stamp_ns`, or nullopt when none is within
  /// `tolerance_ns` of it.
  std::optional<std::size_t> find_stamp(std::int64_t stamp_ns, std::int64_t tolerance_ns) const;

 private:
  std::vector<RingFrame> slots_;
  std::size_t head_ = 0;  ///< slot of the oldest frame
  std::size_t size_ = 0;
};

}  // namespace vireo::tracking
