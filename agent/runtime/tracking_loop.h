/// @file
/// The tracking loop (paper §5): every frame of the pan-tilt camera goes into the frame ring and
/// the tracker; the target centre goes into the servoing controllers, whose outputs command the
/// platform's servos and, when engaged, the vehicle's heading through the source's actuators
/// (the simulator's; a dataset has none and the commands are only reported). Where the commands
/// move the platform, each frame goes to the servoing with the platform's reported commands at
/// that frame, so a loop running late does not act again on moves the frame does not show yet
/// (control/servoing.h, "Latency compensation"). Publishes a
/// TrackingState per frame and writes tracking.csv (design.md §3.1) with --estimates.
///
/// The platform's geometry (pixels and radians per servo count, the tilt's zero, the pan's
/// straight-ahead count) comes from the camera's calibration (runtime::servo_config). A camera
/// without a pan-tilt mount in its calibration is tracked without servoing: no platform or
/// heading commands, tracking.csv's pan_cmd and tilt_cmd empty (NaN), and the reason logged
/// once at create().
///
/// Threads: on_frame()/on_state() run on the source thread and hand the frame to the loop's
/// worker (latest wins in real time; lock-step and wait-for-completion with --speed max, so a
/// closed-loop run is deterministic). select()/release()/set_heading_control() come from the
/// I/O thread (operator commands) and wait for the loop's lock briefly; the answer is the
/// tracker's verdict.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "control/servoing.h"
#include "protocol/schema.h"
#include "runtime/csv_file.h"
#include "runtime/loop_worker.h"
#include "runtime/options.h"
#include "runtime/servo_geometry.h"
#include "sensor/frame_source.h"
#include "tracking/tracker.h"

namespace vireo::runtime {

struct TrackingLoopConfig {
  /// What each frame gave: the frame as tracked, the tracker's answer and the servoing's tick
  /// (commands as sent). Called on the loop's worker after the frame's row and message; for
  /// closed-loop tests against truth and, later, the flight logger. Must not call back.
  using Observe = std::function<void(const sensor::Frame&, const tracking::TrackResult&,
                                     const control::ServoTick&)>;

  /// The --select selection applied (why = "") or refused (why = the reason) on `frame`. Called
  /// on the loop's worker; for the flight log's event. Must not call back.
  using Scripted = std::function<void(const ScriptedSelect&, const sensor::Frame& frame,
                                      const std::string& why)>;

  bool lockstep = false;
  std::optional<std::filesystem::path> estimates_dir;
  std::optional<ScriptedSelect> select;  ///< --select (this camera's)
  bool heading_control = false;          ///< --heading-control: the operator's switch at start
  /// The servoing's latency compensation where the source reports the platform's commands
  /// (control/servoing.h); off only to show what it buys (tests/closed_loop).
  bool latency_compensation = true;
  Observe observe;       ///< optional
  Scripted on_scripted;  ///< optional
};

class TrackingLoop {
 public:
  using Publish = std::function<void(const protocol::TrackingState&)>;
  using Log = std::function<void(const std::string&)>;

  /// Fails when tracking.csv cannot be created.
  static base::Result<std::unique_ptr<TrackingLoop>, std::string> create(
      const sensor::CameraInfo& camera, const control::ControllerSet& controllers,
      sensor::Actuators* actuators, TrackingLoopConfig config, Publish publish, Log log);
  ~TrackingLoop();

  const std::string& camera() const { return camera_.name; }
  /// Whether the camera's platform is servoed; when not, why (logged once at create()).
  bool servoing() const { return servo_config_.has_value(); }
  const std::string& no_servo_reason() const { return no_servo_reason_; }

  // Source thread.
  void on_frame(const sensor::Frame& frame);
  void on_onboard(const sensor::OnboardSample& s);
  void on_pantilt(const sensor::PanTiltSample& s);

  // Any thread (operator commands): "" when applied, else the reason.
  std::string select(const protocol::SelectTemplate& s);
  std::string release();
  void set_heading_control(bool on);

  protocol::LoopStat stat(std::int64_t now_ns) const { return worker_->stat(now_ns); }
  /// The CSV's first write error, if any.
  std::string error() const;
  /// "" or the frames the loop failed on (LoopWorker::failure).
  std::string failure() const { return worker_->failure(); }

 private:
  TrackingLoop(const sensor::CameraInfo& camera, const control::ControllerSet& controllers,
               sensor::Actuators* actuators, TrackingLoopConfig config, Publish publish, Log log);
  void process(const sensor::Frame& frame, double vehicle_yaw_rad, double pan_cmd, double tilt_cmd,
               bool cmd_reported);
  /// "" when applied (and *used_frame_id, when given, is the ring frame the template came from).
  std::string apply_selection(const cv::Rect2d& box, std::optional<std::uint64_t> frame_id,
                              std::int64_t stamp_ns, std::uint64_t* used_frame_id = nullptr);
  void row(const sensor::Frame& f, const tracking::TrackResult& r, const control::ServoTick& t);

  sensor::CameraInfo camera_;
  const control::ControllerSet& controllers_;
  sensor::Actuators* actuators_;
  TrackingLoopConfig config_;
  Publish publish_;
  Log log_;
  std::unique_ptr<CsvFile> csv_;
  /// The platform's geometry from the camera's calibration (servo_config), or nullopt and the
  /// reason: a camera without a pan-tilt mount is tracked without servoing.
  std::optional<control::ServoConfig> servo_config_;
  std::string no_servo_reason_;

  // Source thread only.
  double vehicle_yaw_rad_ = 0;
  double pantilt_cmd_[2] = {127.5, 127.5};
  bool pantilt_reported_ = false;  ///< the source has reported the platform's commands
  std::int64_t first_stamp_ns_ = -1;
  bool scripted_done_ = false;

  // The loop's state, under mutex_ (the worker and operator commands).
  mutable std::mutex mutex_;
  tracking::FrameRing ring_;
  tracking::Tracker tracker_;
  std::unique_ptr<control::Servoing> servo_;  ///< made at the first selection
  bool heading_enabled_;
  bool heading_commanded_ = false;               ///< the actuators hold our heading now
  double last_pantilt_cmd_[2] = {127.5, 127.5};  ///< the platform's commands as of the last frame

  std::unique_ptr<LoopWorker> worker_;  ///< last: joined first
};

}  // namespace vireo::runtime
