/// @file
/// The agent process: owns the io_context and its thread, and wires its parts together: the link
/// (agent_link.h: session, commands, controller transfers), the source thread (source_pump.h:
/// frames from the simulator, a dataset or a camera; recording), the vision loops
/// (vision_loops.h) and the telemetry (telemetry.h, telemetry_publisher.h). Stops cleanly on
/// SIGINT/SIGTERM, after --duration, or when the source ends.
///
/// Everything the agent takes in or sends out passes through one of its funnels, which is where the
/// flight log (flight_log.h) subscribes: on_source_event() sees every event of the source (source
/// thread), deliver() every estimate and state broadcast, deliver_health() every AgentHealth and
/// deliver_thumbnail() every thumbnail (I/O thread). Commands and their outcomes come from
/// AgentLink::on_command_done (I/O thread).
///
/// Thread-safety: construct and run() on one thread (the main thread, which joins the I/O thread);
/// request_stop() from any thread.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "control/controller_set.h"
#include "protocol/auth.h"
#include "protocol/schema.h"
#include "runtime/agent_link.h"
#include "runtime/flight_log.h"
#include "runtime/options.h"
#include "runtime/probation_watch.h"
#include "runtime/source_pump.h"
#include "runtime/telemetry.h"
#include "runtime/telemetry_publisher.h"
#include "runtime/vision_loops.h"

namespace vireo::runtime {

class Agent {
 public:
  /// Wraps the source the agent opened before its events reach the funnels; for tests that
  /// watch a flight as the loops see it (e.g. the simulator's truth at each frame).
  using SourceDecorator =
      std::function<std::unique_ptr<sensor::FrameSource>(std::unique_ptr<sensor::FrameSource>)>;

  /// `key` is required unless options.no_link.
  Agent(AgentOptions options, std::optional<protocol::Key> key, SourceDecorator decorate = {});
  ~Agent();

  /// Runs until a signal, the duration, or request_stop(). Returns the process exit code.
  int run();
  /// Thread-safe.
  void request_stop();

 private:
  void log(const std::string& line) const;
  /// Checks --source (scenario, dataset, device) and returns what the pump will open; an error
  /// is one line for the operator.
  base::Result<SourcePump::Factory, std::string> prepare_source();
  /// The flight log unless --no-log, with the controllers it starts with; 0 or the exit code.
  /// A dated default that cannot be made is a warning (the flight goes on without it); a --log
  /// FILE that cannot be is an error.
  int open_flight_log();
  /// The link unless --no-link; 0 or the exit code (logged).
  int open_link();
  /// SIGINT, SIGTERM and (unless the source's clock times the run) --duration stop the run.
  void watch_for_stop(bool source_times_duration);
  /// Starts the source thread and the vehicle state stream.
  void start_source(SourcePump::Factory factory, bool source_times_duration);
  /// Runs the io_context on the I/O thread until request_stop(); this thread joins it.
  void run_io();

  // The funnels (see @file).
  void on_source_event(const sensor::Event& e);
  /// Posts `m` to the I/O thread, for deliver() (any thread).
  void publish(protocol::Message m);
  void deliver(const protocol::Message& m);
  void deliver_health(protocol::AgentHealth h);
  void deliver_thumbnail(const std::vector<std::uint8_t>& bytes);
  void on_command_done(const protocol::Command& c, const std::string& outcome);
  /// A probation started or ended: to the ground stations, the log (with the file now running
  /// after a rollback) and the console (the watch logs the line).
  void on_probation(const protocol::ProbationStatus& s, bool rolled_back);
  /// With every health message: the RecordingStatus (to the ground stations and the log), the
  /// console's warning when the log stopped, the link peers' comings and goings, and the health
  /// itself into the log.
  void watch_log_and_peers(const protocol::AgentHealth& h);
  /// Why the run stops, for the log's "stop" event (I/O thread, or the source thread's end).
  void set_stop_reason(const std::string& why);

  AgentOptions options_;
  std::optional<protocol::Key> key_;
  SourceDecorator decorate_;
  boost::asio::io_context io_;
  boost::asio::signal_set signals_;
  boost::asio::steady_timer duration_timer_;
  std::int64_t start_ns_ = 0;
  std::unique_ptr<control::ControllerSet> controllers_;
  std::unique_ptr<FlightLog> flight_log_;      ///< null with --no-log; outlives the threads below
  std::unique_ptr<ProbationWatch> probation_;  ///< made after the controllers load
  std::string log_problem_;                    ///< why there is no log although one was asked for
  bool warned_log_stopped_ = false;            ///< I/O thread
  std::map<std::string, bool> peer_alive_;     ///< I/O thread
  std::mutex stop_mutex_;
  std::string stop_reason_ = "stopped";  ///< under stop_mutex_
  std::string last_source_error_;        ///< under stop_mutex_
  Telemetry telemetry_;
  VisionLoops loops_;
  TelemetryPublisher publisher_;
  std::unique_ptr<AgentLink> link_;  ///< null with --no-link
  std::unique_ptr<SourcePump> pump_;
  std::atomic<int> exit_code_{0};
};

}  // namespace vireo::runtime
