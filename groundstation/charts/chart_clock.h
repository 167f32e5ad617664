/// @file
/// Chart time for the panels that plot against the agent's source time: seconds since the first
/// stamp after the last reset, the newest stamp seen, and the restart rule (a stamp far behind
/// the newest means a new agent or a dataset replayed from its start, so the panel starts again).
/// A plain value; no Qt.
#pragma once

#include <algorithm>
#include <cstdint>

namespace vireo::gscharts {

class ChartClock {
 public:
  /// A stamp this far behind the newest means the source restarted.
  static constexpr double kRestartBackS = 1;

  /// True if `stamp_ns` would restart the clock: the caller clears its lines, then accept()s.
  bool restartsAt(std::int64_t stamp_ns) const {
    return started_ && static_cast<double>(newest_ns_ - stamp_ns) / 1e9 > kRestartBackS;
  }
  /// The first stamp after reset() becomes the origin; later ones move the newest forward.
  void accept(std::int64_t stamp_ns) {
    if (!started_) {
      started_ = true;
      origin_ns_ = newest_ns_ = stamp_ns;
    }
    newest_ns_ = std::max(newest_ns_, stamp_ns);
  }
  void reset() { *this = ChartClock(); }

  bool started() const { return started_; }
  /// Chart time of `stamp_ns`, s (may be negative for a late stamp before the origin).
  double seconds(std::int64_t stamp_ns) const {
    return static_cast<double>(stamp_ns - origin_ns_) / 1e9;
  }
  /// Chart time of the newest stamp accepted.
  double newestSeconds() const { return seconds(newest_ns_); }

 private:
  bool started_ = false;
  std::int64_t origin_ns_ = 0;
  std::int64_t newest_ns_ = 0;
};

}  // namespace vireo::gscharts
