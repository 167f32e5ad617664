#include "tracking/tracking_state_ring.h"

#include <cstdlib>

namespace vireo::gstracking {

namespace {
constexpr std::int64_t kRestartBackNs = 1'000'000'000;
}

void TrackingStateRing::push(const protocol::TrackingState& state) {
  if (!states_.empty()) {
    const std::int64_t newest_ns = states_.back().stamp_ns;
    if (newest_ns - state.stamp_ns > kRestartBackNs) {
      states_.clear();
    } else if (state.stamp_ns < newest_ns) {
      return;  // a late duplicate or reordered datagram: the ring stays ordered
    }
  }
  states_.push_back(state);
  while (!states_.empty() && state.stamp_ns - states_.front().stamp_ns > kSpanNs)
    states_.pop_front();
}

const protocol::TrackingState* TrackingStateRing::best_match(std::uint64_t frame_sequence,
                                                             std::int64_t stamp_ns) const {
  const protocol::TrackingState* nearest = nullptr;
  std::int64_t nearest_ns = kMatchToleranceNs + 1;
  for (auto it = states_.rbegin(); it != states_.rend(); ++it) {
    if (it->frame_sequence == frame_sequence && it->stamp_ns == stamp_ns) return &*it;
    const std::int64_t d = std::llabs(it->stamp_ns - stamp_ns);
    if (d < nearest_ns) {
      nearest_ns = d;
      nearest = &*it;
    }
  }
  return nearest;
}

}  // namespace vireo::gstracking
