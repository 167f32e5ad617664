#include "live/video_status.h"

namespace vireo::gslive {

double video_age_ms(std::int64_t now_ns, std::int64_t arrived_ns, std::uint32_t encode_us,
                    float rtt_ms) {
  const double since_arrival_ms = static_cast<double>(now_ns - arrived_ns) / 1e6;
  const double one_way_ms = rtt_ms > 0 ? rtt_ms / 2.0 : 0.0;
  return since_arrival_ms + encode_us / 1000.0 + one_way_ms;
}

VideoStatus classify_age(double age_ms) {
  if (age_ms > kVeryStaleMs) return VideoStatus::very_stale;
  if (age_ms > kStaleMs) return VideoStatus::stale;
  return VideoStatus::live;
}

const char* to_string(VideoStatus s) {
  switch (s) {
    case VideoStatus::none:
      return "no video";
    case VideoStatus::live:
      return "live";
    case VideoStatus::stale:
      return "stale";
    case VideoStatus::very_stale:
      return "very stale";
  }
  return "unknown";
}

void RateMeter::add(std::int64_t arrived_ns) {
  arrivals_.push_back(arrived_ns);
}

double RateMeter::rate_hz(std::int64_t now_ns) {
  while (!arrivals_.empty() && arrivals_.front() < now_ns - window_ns_) arrivals_.pop_front();
  if (arrivals_.size() < 2) return 0;
  const double span_s = static_cast<double>(arrivals_.back() - arrivals_.front()) / 1e9;
  return span_s > 0 ? static_cast<double>(arrivals_.size() - 1) / span_s : 0;
}

}  // namespace vireo::gslive
