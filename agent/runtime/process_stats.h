/// @file
/// CPU load and resident memory of this process, from /proc/self.
#pragma once

#include <cstdint>

namespace vireo::runtime {

/// Not thread-safe; sample from one thread.
class ProcessSampler {
 public:
  struct Sample {
    float cpu_load_pct = 0;  ///< since the previous sample; 100 = one core busy
    std::uint64_t rss_bytes = 0;
  };
  /// `now_ns` from the steady clock.
  Sample sample(std::int64_t now_ns);

 private:
  std::int64_t last_ns_ = -1;
  double last_cpu_s_ = 0;
};

}  // namespace vireo::runtime
