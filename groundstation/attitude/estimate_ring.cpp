#include "attitude/estimate_ring.h"

#include <algorithm>
#include <cstdlib>

namespace vireo::gsattitude {

void EstimateRing::add(const protocol::AttitudeEstimate& estimate) {
  if (!estimates_.empty() && estimates_.back().stamp_ns - estimate.stamp_ns > kKeepNs) clear();
  const auto at = std::upper_bound(
      estimates_.begin(), estimates_.end(), estimate.stamp_ns,
      [](std::int64_t stamp, const protocol::AttitudeEstimate& e) { return stamp < e.stamp_ns; });
  estimates_.insert(at, estimate);
  const std::int64_t newest_ns = estimates_.back().stamp_ns;
  while (estimates_.size() > kMaxEstimates || newest_ns - estimates_.front().stamp_ns > kKeepNs) {
    estimates_.pop_front();
  }
}

const protocol::AttitudeEstimate* EstimateRing::closest(std::int64_t stamp_ns,
                                                        std::int64_t max_diff_ns) const {
  const auto after = std::lower_bound(
      estimates_.begin(), estimates_.end(), stamp_ns,
      [](const protocol::AttitudeEstimate& e, std::int64_t stamp) { return e.stamp_ns < stamp; });
  const protocol::AttitudeEstimate* best = nullptr;
  std::int64_t best_diff = max_diff_ns;
  const auto consider = [&](const protocol::AttitudeEstimate& e) {
    const std::int64_t diff = std::llabs(e.stamp_ns - stamp_ns);
    if (diff <= best_diff) {
      best = &e;
      best_diff = diff;
    }
  };
  if (after != estimates_.end()) consider(*after);
  if (after != estimates_.begin()) consider(*std::prev(after));
  return best;
}

}  // namespace vireo::gsattitude
