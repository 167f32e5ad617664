/// @file
/// How old the live picture is and how fast it comes: pure functions of timestamps, so the
/// widget's label can be tested without waiting on a clock.
#pragma once

#include <cstdint>
#include <deque>

namespace vireo::gslive {

/// Age of a thumbnail at `now_ns` (steady clock), in ms: the time since it arrived, plus
/// `encode_us` (frame reaching the agent's telemetry -> sent: resize and JPEG encoding), plus half
/// the link's round-trip time as the one-way network delay (0 when the RTT is unknown, < 0). It
/// leaves out what happened before the frame reached telemetry (exposure, the vision loops) and
/// the chunks' queueing beyond what the RTT shows, so it is a lower bound of the real latency.
double video_age_ms(std::int64_t now_ns, std::int64_t arrived_ns, std::uint32_t encode_us,
                    float rtt_ms);

enum class VideoStatus {
  none,        ///< no thumbnail yet (or since the camera changed): "no video"
  live,        ///< age <= kStaleMs
  stale,       ///< kStaleMs < age <= kVeryStaleMs: amber
  very_stale,  ///< age > kVeryStaleMs: red
};
inline constexpr double kStaleMs = 500;
inline constexpr double kVeryStaleMs = 2000;

VideoStatus classify_age(double age_ms);
const char* to_string(VideoStatus s);

/// Frame rate over a sliding window of arrival times: (n - 1) / (newest - oldest) for the n
/// arrivals within the window before `now`; 0 with fewer than two.
class RateMeter {
 public:
  explicit RateMeter(std::int64_t window_ns = 2'000'000'000) : window_ns_(window_ns) {}
  void add(std::int64_t arrived_ns);
  double rate_hz(std::int64_t now_ns);
  void clear() { arrivals_.clear(); }

 private:
  std::int64_t window_ns_;
  std::deque<std::int64_t> arrivals_;
};

}  // namespace vireo::gslive
