/// @file
/// The agent process: owns the io_context and its thread, the link, the source thread (frames
/// from the simulator, a dataset or a camera; recording) and the loops; stops cleanly on
/// SIGINT/SIGTERM, after --duration, or when the source ends.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include <atomic>
#include <memory>
#include <optional>

#include "control/controller_set.h"
#include "link/link.h"
#include "runtime/attitude_loop.h"
#include "runtime/loop_meter.h"
#include "runtime/options.h"
#include "runtime/process_stats.h"
#include "runtime/source_pump.h"
#include "runtime/stereo_loop.h"
#include "runtime/telemetry.h"
#include "runtime/tracking_loop.h"

namespace vireo::runtime {

class Agent {
 public:
  /// `key` is required unless options.no_link.
  Agent(AgentOptions options, std::optional<protocol::Key> key);
  ~Agent();

  /// Runs until a signal, the duration, or request_stop(). Returns the process exit code.
  int run();
  /// Thread-safe.
  void request_stop();

 private:
  void schedule_health();
  void send_health();
  void schedule_state();
  std::string apply(const protocol::Command& c);
  std::string apply_controller(const protocol::SetController& c);
  void keep_transfer(const protocol::Transfer& t);
  /// Source thread: makes the vision loops for the source's cameras; "" or why not.
  std::string open_loops(sensor::FrameSource& source);
  void close_loops();
  void dispatch(const sensor::Event& e);
  /// The tracking loop, if the source has a tracking camera (any thread).
  std::shared_ptr<TrackingLoop> tracking_loop() const;
  /// Posts `m` to the I/O thread for every live peer.
  void publish(protocol::Message m);
  void log(const std::string& line) const;
  /// Checks --source (scenario, dataset, device) and returns what the pump will open; an error
  /// is one line for the operator.
  base::Result<SourcePump::Factory, std::string> prepare_source();

  AgentOptions options_;
  std::optional<protocol::Key> key_;
  boost::asio::io_context io_;
  boost::asio::signal_set signals_;
  boost::asio::steady_timer health_timer_;
  boost::asio::steady_timer duration_timer_;
  boost::asio::steady_timer state_timer_;
  std::chrono::steady_clock::time_point next_state_{};
  std::unique_ptr<link::Link> link_;
  std::int64_t start_ns_ = 0;
  std::int64_t next_health_ns_ = 0;
  double health_rate_hz_;
  std::uint32_t commands_applied_ = 0;
  std::unique_ptr<SourcePump> pump_;
  Telemetry telemetry_;
  mutable std::mutex loops_mutex_;  ///< guards the pointers; the loops are thread-safe
  std::shared_ptr<TrackingLoop> tracking_;
  // Source thread only (made in open_loops, destroyed in close_loops).
  std::unique_ptr<AttitudeLoop> attitude_;
  std::unique_ptr<StereoLoop> stereo_;
  std::vector<protocol::LoopStat> vision_stats_;  ///< guarded by loops_mutex_
  std::int64_t vision_stats_ns_ = 0;              ///< source thread only
  std::unique_ptr<control::ControllerSet> controllers_;
  /// Controller files received as transfers, newest last (io thread only); set_controller
  /// names one by its SHA-256.
  struct ReceivedFile {
    control::Sha256 sha256;
    std::uint32_t transfer_id;
    std::string text;
  };
  std::vector<ReceivedFile> received_files_;
  std::atomic<int> exit_code_{0};
  LoopMeter health_meter_;
  ProcessSampler sampler_;
  ProcessSampler::Sample last_sample_;
  std::int64_t last_sample_ns_ = -1;
};

}  // namespace vireo::runtime
