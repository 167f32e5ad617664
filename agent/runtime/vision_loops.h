/// @file
/// The agent's vision loops, made for the cameras of the source once it is open: attitude on
/// cam_omni, stereo on cam_left with cam_right, tracking (with the servoing controllers and the
/// source's actuators) on cam_track or the camera of --select. Each loop runs on its own worker;
/// this class hands them the source's events and keeps their rates for health.
///
/// Thread-safety: open(), close() and dispatch() run on the source thread (SourcePump's on_open,
/// on_close and on_event); tracking() and stats() may be called from any thread (the I/O thread's
/// commands and health). The loops publish from their workers.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "control/controller_set.h"
#include "protocol/schema.h"
#include "runtime/attitude_loop.h"
#include "runtime/options.h"
#include "runtime/stereo_loop.h"
#include "runtime/tracking_loop.h"
#include "sensor/frame_source.h"

namespace vireo::runtime {

class VisionLoops {
 public:
  /// Each loop's estimates (AttitudeEstimate, StereoEstimate, TrackingState), from its worker.
  using Publish = std::function<void(protocol::Message)>;
  using Log = std::function<void(const std::string&)>;

  /// Takes --speed, --estimates, --select and --heading-control from `options`.
  VisionLoops(const AgentOptions& options, Publish publish, Log log);

  /// Makes the loops for the source's cameras; "" or why not (the operator's error: the run ends
  /// with exit code 2). `controllers` outlives the loops.
  std::string open(sensor::FrameSource& source, const control::ControllerSet& controllers);
  /// Logs what the loops failed on (an estimates file that could not be written, frames a loop
  /// threw on) and destroys them, while the source (its actuators) still exists. False when one
  /// failed: the run's estimates are incomplete.
  bool close();
  /// One event of the source to the loops that take it.
  void dispatch(const sensor::Event& e);

  /// The --select selection's outcome (TrackingLoopConfig::on_scripted); set before open().
  TrackingLoopConfig::Scripted on_scripted_select;
  /// Each tracking frame's tracker answer and controller tick (TrackingLoopConfig::observe), on
  /// the tracking worker; set before open().
  TrackingLoopConfig::Observe on_tracking_tick;

  /// The tracking loop, if the source has a tracking camera.
  std::shared_ptr<TrackingLoop> tracking() const;
  /// The loops' rates for AgentHealth: attitude and stereo as of the last dispatch (refreshed
  /// every 200 ms), tracking at `now_ns`.
  std::vector<protocol::LoopStat> stats(std::int64_t now_ns) const;

 private:
  bool lockstep_;
  std::optional<std::filesystem::path> estimates_dir_;
  std::optional<ScriptedSelect> select_;
  bool heading_control_;
  Publish publish_;
  Log log_;

  mutable std::mutex mutex_;  ///< guards the pointer and vision_stats_; the loops are thread-safe
  std::shared_ptr<TrackingLoop> tracking_;
  // Source thread only (made in open, destroyed in close).
  std::unique_ptr<AttitudeLoop> attitude_;
  std::unique_ptr<StereoLoop> stereo_;
  std::vector<protocol::LoopStat> vision_stats_;  ///< guarded by mutex_
  std::int64_t vision_stats_ns_ = 0;              ///< source thread only
};

}  // namespace vireo::runtime
