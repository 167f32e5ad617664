#include "runtime/loop_meter.h"

#include <algorithm>

namespace vireo::runtime {

namespace {
constexpr std::int64_t kSecond = 1'000'000'000;
}

void LoopMeter::mark(std::int64_t start_ns, std::int64_t busy_ns) {
  if (static_cast<double>(busy_ns) > period_s_ * 1e9) ++overruns_;
  starts_.push_back(start_ns);
  while (starts_.size() > 1 && start_ns - starts_.front() > kSecond) starts_.pop_front();
}

protocol::LoopStat LoopMeter::stat(std::int64_t now_ns) const {
  protocol::LoopStat s;
  s.name = name_;
  s.overruns = overruns_;
  std::int64_t worst = 0;
  int in_window = 0;
  for (std::size_t i = 0; i < starts_.size(); ++i) {
    if (now_ns - starts_[i] <= kSecond) ++in_window;
    if (i > 0) worst = std::max(worst, starts_[i] - starts_[i - 1]);
  }
  s.rate_hz = static_cast<float>(in_window);
  s.period_max_ms = static_cast<float>(static_cast<double>(worst) / 1e6);
  return s;
}

}  // namespace vireo::runtime
