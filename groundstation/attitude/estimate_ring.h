/// @file
/// The attitude estimates of the last couple of seconds, looked up by stamp. The thumbnail of an
/// omni frame and the estimate of that frame carry the same source stamp, but they travel
/// separately (the estimate after the vision loop, the thumbnail after JPEG encoding), so the
/// overlay looks up the frame on screen among the recent estimates instead of taking the newest.
/// Written by AttitudePanel, read by SkylineOverlay (both hold it by shared_ptr). GUI thread only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

#include "protocol/schema.h"

namespace vireo::gsattitude {

class EstimateRing {
 public:
  /// Estimates this much older than the newest are dropped.
  static constexpr std::int64_t kKeepNs = 2'000'000'000;
  /// Bound on memory whatever the camera rate (2 s at 64 Hz).
  static constexpr std::size_t kMaxEstimates = 128;

  /// Inserts in stamp order (a late datagram lands where it belongs). A stamp more than kKeepNs
  /// behind the newest means the source restarted: the ring starts again with it.
  void add(const protocol::AttitudeEstimate& estimate);
  /// The estimate whose stamp_ns is closest to `stamp_ns`, if at most `max_diff_ns` away;
  /// nullptr otherwise. The pointer is valid until the next add() or clear().
  const protocol::AttitudeEstimate* closest(std::int64_t stamp_ns, std::int64_t max_diff_ns) const;
  void clear() { estimates_.clear(); }
  std::size_t size() const { return estimates_.size(); }
  bool empty() const { return estimates_.empty(); }
  /// Precondition: !empty().
  const protocol::AttitudeEstimate& oldest() const { return estimates_.front(); }
  const protocol::AttitudeEstimate& newest() const { return estimates_.back(); }

 private:
  std::deque<protocol::AttitudeEstimate> estimates_;  ///< increasing stamp_ns
};

}  // namespace vireo::gsattitude
