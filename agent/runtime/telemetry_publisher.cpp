#include "runtime/telemetry_publisher.h"

#include <algorithm>
#include <utility>

#include "link/link.h"

namespace vireo::runtime {

using link::steady_now_ns;

TelemetryPublisher::TelemetryPublisher(boost::asio::io_context& io, const AgentOptions& options,
                                       const Telemetry& telemetry, const VisionLoops& loops)
    : telemetry_(telemetry),
      loops_(loops),
      health_timer_(io),
      state_timer_(io),
      health_rate_hz_(options.health_rate_hz),
      state_rate_hz_(options.state_rate_hz),
      health_meter_("health", 1.0 / options.health_rate_hz) {}

void TelemetryPublisher::start_health(std::int64_t start_ns,
                                      const control::ControllerSet& controllers) {
  start_ns_ = start_ns;
  controllers_ = &controllers;
  next_health_ns_ = steady_now_ns();
  schedule_health();
}

void TelemetryPublisher::start_state() {
  schedule_state();
}

void TelemetryPublisher::stop() {
  health_timer_.cancel();
  state_timer_.cancel();
}

void TelemetryPublisher::set_health_rate(double rate_hz) {
  health_rate_hz_ = rate_hz;
  health_meter_.set_period(1.0 / rate_hz);
  next_health_ns_ = steady_now_ns();
}

void TelemetryPublisher::schedule_health() {
  // Absolute deadlines so the rate does not drift with the time spent sending.
  next_health_ns_ += static_cast<std::int64_t>(1e9 / health_rate_hz_);
  const std::int64_t wait = std::max<std::int64_t>(0, next_health_ns_ - steady_now_ns());
  health_timer_.expires_after(std::chrono::nanoseconds(wait));
  health_timer_.async_wait([this](const boost::system::error_code& error) {
    if (error) return;
    const std::int64_t start = steady_now_ns();
    send_health();
    health_meter_.mark(start, steady_now_ns() - start);
    if (steady_now_ns() > next_health_ns_ + 1'000'000'000) next_health_ns_ = steady_now_ns();
    schedule_health();
  });
}

void TelemetryPublisher::send_health() {
  const std::int64_t now = steady_now_ns();
  // /proc is read once per second, not per message.
  if (last_sample_ns_ < 0 || now - last_sample_ns_ >= 1'000'000'000) {
    last_sample_ = sampler_.sample(now);
    last_sample_ns_ = now;
  }
  if (!on_health) return;
  protocol::AgentHealth h;
  h.uptime_ms = static_cast<std::uint64_t>((now - start_ns_) / 1'000'000);
  h.cpu_load_pct = last_sample_.cpu_load_pct;
  h.rss_bytes = last_sample_.rss_bytes;
  h.health_rate_hz = static_cast<float>(health_rate_hz_);
  h.loops.push_back(health_meter_.stat(now));
  const std::vector<protocol::LoopStat> loops = loops_.stats(now);
  h.loops.insert(h.loops.end(), loops.begin(), loops.end());
  h.source = telemetry_.source();
  h.cameras = telemetry_.cameras();
  h.thumbnails = telemetry_.thumbnails();
  for (const control::SlotStatus& s : controllers_->status()) {
    protocol::ControllerStatus c;
    c.slot = s.slot;
    c.version = s.version;
    c.sha256.assign(s.sha256.begin(), s.sha256.end());
    c.history = static_cast<std::uint8_t>(std::min<std::size_t>(s.history.size(), 255));
    h.controllers.push_back(std::move(c));
  }
  on_health(std::move(h));
}

void TelemetryPublisher::schedule_state() {
  // Absolute deadlines, as for health: the rate does not drift with the time spent sending.
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / state_rate_hz_));
  const auto now = std::chrono::steady_clock::now();
  next_state_ = next_state_ == std::chrono::steady_clock::time_point{} || next_state_ + period < now
                    ? now + period
                    : next_state_ + period;
  state_timer_.expires_at(next_state_);
  state_timer_.async_wait([this](const boost::system::error_code& error) {
    if (error) return;
    if (on_state) {
      if (auto state = telemetry_.vehicle_state()) on_state(*state);
    }
    schedule_state();
  });
}

}  // namespace vireo::runtime
