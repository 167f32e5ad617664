/// @file
/// The agent's source thread: pulls events from the FrameSource (simulator, dataset, camera) in
/// timestamp order, records them when asked (--record-dataset), hands them to the consumers (the
/// vision loops, telemetry) and reports progress for long offline runs.
///
/// Thread-safety: construct, start and stop from one thread; `on_event` runs on the pump thread;
/// `stats()` may be called from any thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "base/result.h"
#include "sensor/frame_source.h"

namespace vireo::runtime {

struct PumpConfig {
  bool realtime = true;                   ///< pace non-live sources to the wall clock
  double duration_s = 0;                  ///< of source time; 0 = until the source ends
  bool source_enforces_duration = false;  ///< the source itself stops at duration_s (simulator)
  std::optional<std::filesystem::path> record_dir;
  bool progress = false;  ///< report progress on stderr
  /// stderr is a terminal: rewrite one line twice a second; otherwise a line every 5 s.
  bool progress_terminal = true;
};

struct PumpStats {
  std::uint64_t events = 0;
  std::uint64_t frames = 0;
  std::int64_t first_stamp_ns = -1;
  std::int64_t last_stamp_ns = -1;
};

/// "1234 frames, 98.7 frames/s, 42% (12.6 of 30.0 s), 17 s left" (time left once known).
std::string progress_line(std::uint64_t frames, double elapsed_s, double done_s, double total_s);

class SourcePump {
 public:
  using Factory = std::function<base::Result<std::unique_ptr<sensor::FrameSource>, std::string>()>;
  using Log = std::function<void(const std::string&)>;
  /// Called once on the pump thread when the pump ends by itself: 0 = source ended or the
  /// duration was reached, 1 = a failure (logged), 2 = on_open refused the source. A failure
  /// (an exception out of the source or a consumer too: "vireo-agent: source thread: <what>")
  /// is reported even after stop().
  using Finished = std::function<void(int exit_code)>;

  SourcePump(Factory factory, PumpConfig config, Log log, Finished finished);
  ~SourcePump();

  /// Consumers of every event (set before start()).
  std::function<void(const sensor::Event&)> on_event;
  /// Called once the source exists, before its first event (set before start()). A non-empty
  /// answer is an error for the operator: it is logged and the pump ends with exit code 2.
  std::function<std::string(sensor::FrameSource&)> on_open;
  /// Called after the last event, while the source still exists (set before start()).
  std::function<void()> on_close;

  void start();
  /// Asks the thread to stop after the current event and joins it.
  void stop();
  PumpStats stats() const;
  /// The source's actuators once it exists (nullptr before, after, or for sources without any).
  /// Use it from `on_event` (the pump thread) or while the pump runs.
  sensor::Actuators* actuators() const { return actuators_.load(); }

 private:
  void run();
  int run_source();
  int pump(sensor::FrameSource& source);

  Factory factory_;
  PumpConfig config_;
  Log log_;
  Finished finished_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<sensor::Actuators*> actuators_{nullptr};
  mutable std::mutex mutex_;
  PumpStats stats_;
};

}  // namespace vireo::runtime
