/// @file
/// The last ~2 s of TrackingState (source time), so an overlay can draw the tracker's box for the
/// thumbnail on screen rather than for the newest tracking frame: thumbnails come at ~10 Hz and
/// states at the tracking-camera rate (30 Hz), and either may arrive first. A plain value; no Qt.
#pragma once

#include <cstdint>
#include <deque>

#include "protocol/schema.h"

namespace vireo::gstracking {

class TrackingStateRing {
 public:
  /// States older than this (behind the newest) are dropped.
  static constexpr std::int64_t kSpanNs = 2'000'000'000;
  /// best_match() accepts a state at most this far from the asked stamp (3 frames at 30 Hz).
  static constexpr std::int64_t kMatchToleranceNs = 100'000'000;

  /// Appends `state`. A stamp more than 1 s behind the newest means the source restarted (a new
  /// agent, a replay): the ring starts again with it.
  void push(const protocol::TrackingState& state);
  void clear() { states_.clear(); }

  /// The state of frame `frame_sequence` if it is held with that stamp; else the one nearest to
  /// `stamp_ns` within kMatchToleranceNs; else nullptr. Valid until the next push() or clear().
  const protocol::TrackingState* best_match(std::uint64_t frame_sequence,
                                            std::int64_t stamp_ns) const;
  const protocol::TrackingState* newest() const {
    return states_.empty() ? nullptr : &states_.back();
  }
  std::size_t size() const { return states_.size(); }

 private:
  std::deque<protocol::TrackingState> states_;  ///< in arrival order, stamps increasing
};

}  // namespace vireo::gstracking
