/// @file
/// What the agent streams on its own timers: AgentHealth at --health-rate (uptime, the process's
/// CPU and memory, the health timer's and the loops' rates, the source and its cameras, the
/// thumbnail settings, the running controllers) and the newest VehicleState at --state-rate. The
/// link adds its own part of health (the commands applied, each peer's counters) as it sends it.
///
/// Thread-safety: construct on any thread; every other member runs on the I/O thread (the
/// io_context's), where the timers fire.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <cstdint>
#include <functional>

#include "control/controller_set.h"
#include "protocol/schema.h"
#include "runtime/loop_meter.h"
#include "runtime/options.h"
#include "runtime/process_stats.h"
#include "runtime/telemetry.h"
#include "runtime/vision_loops.h"

namespace vireo::runtime {

class TelemetryPublisher {
 public:
  /// Takes --health-rate and --state-rate from `options`; `telemetry` and `loops` outlive it.
  TelemetryPublisher(boost::asio::io_context& io, const AgentOptions& options,
                     const Telemetry& telemetry, const VisionLoops& loops);

  /// Where each message goes (set before the timers start).
  std::function<void(protocol::AgentHealth)> on_health;
  std::function<void(const protocol::VehicleState&)> on_state;

  /// Health from now on; uptime counts from `start_ns` (steady clock). `controllers` outlives it.
  void start_health(std::int64_t start_ns, const control::ControllerSet& controllers);
  /// Vehicle states from now on (a run with a source).
  void start_state();
  /// Cancels both timers.
  void stop();
  /// set_health_rate; `rate_hz` checked by the caller. The next message goes out one new period
  /// from now.
  void set_health_rate(double rate_hz);

 private:
  void schedule_health();
  void send_health();
  void schedule_state();

  const Telemetry& telemetry_;
  const VisionLoops& loops_;
  const control::ControllerSet* controllers_ = nullptr;
  boost::asio::steady_timer health_timer_;
  boost::asio::steady_timer state_timer_;
  double health_rate_hz_;
  double state_rate_hz_;
  std::int64_t start_ns_ = 0;
  std::int64_t next_health_ns_ = 0;
  std::chrono::steady_clock::time_point next_state_{};
  LoopMeter health_meter_;
  ProcessSampler sampler_;
  ProcessSampler::Sample last_sample_;
  std::int64_t last_sample_ns_ = -1;
};

}  // namespace vireo::runtime
