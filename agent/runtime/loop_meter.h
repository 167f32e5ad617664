/// @file
/// Rate, worst period and overruns of a periodic loop. Pure: time is passed in.
#pragma once

#include <cstdint>
#include <deque>
#include <string>

#include "protocol/schema.h"

namespace vireo::runtime {

/// Not thread-safe: each loop owns its meter; copy stat() out.
class LoopMeter {
 public:
  LoopMeter(std::string name, double period_s) : name_(std::move(name)), period_s_(period_s) {}

  /// Marks one iteration that began at `start_ns` and took `busy_ns`.
  void mark(std::int64_t start_ns, std::int64_t busy_ns);
  void set_period(double period_s) { period_s_ = period_s; }
  protocol::LoopStat stat(std::int64_t now_ns) const;

 private:
  std::string name_;
  double period_s_;
  std::deque<std::int64_t> starts_;  ///< iteration starts in the last second
  std::uint32_t overruns_ = 0;
};

}  // namespace vireo::runtime
