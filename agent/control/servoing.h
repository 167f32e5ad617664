/// @file
/// The visual servoing loop of the paper's §5 (the middle loop of the §5.2 cascade): every
/// tracking frame, the target's pixel error from the image centre and its change since the last
/// frame go into the three fuzzy controllers in parallel. Pan and tilt outputs move the
/// platform's servos (counts of the 0..255 scale, clamped to the platform's limits); the heading
/// output is a heading change for the vehicle's flight controller. Heading control is switched
/// on by the operator, and takes over by itself while the platform sits at a pan limit with the
/// target still beyond it (the target is going behind the vehicle).
///
/// No target → hold: the servo commands stay where they are, the heading stays at its last
/// command, and the error history restarts so the first frame after re-acquisition has no
/// derivative kick.
///
/// Pure and real-time: tick() does not allocate. Thread-safety: one thread ticks; the
/// ControllerSet may be changed from any thread (a tick uses one snapshot per controller).
#pragma once

#include <cstdint>
#include <optional>

#include "control/controller_set.h"

namespace vireo::control {

struct ServoConfig {
  double image_width_px = 640;
  double image_height_px = 480;
  double pan_min_cmd = 0, pan_max_cmd = 255;  ///< the platform's servo limits
  double tilt_min_cmd = 0, tilt_max_cmd = 255;
  /// Within this many counts of a pan limit the platform counts as "at the limit".
  double pan_limit_margin_cmd = 2;
  bool heading_enabled = false;  ///< the operator's switch
};

struct ServoTick {
  bool target = false;                  ///< a target centre was given this frame
  double err_u_px = 0, err_v_px = 0;    ///< target centre minus image centre (+ right, + down)
  double derr_u_px = 0, derr_v_px = 0;  ///< change since the previous frame with a target
  double pan_move_cnt = 0, tilt_move_cnt = 0;  ///< controller outputs (0 when holding)
  double pan_cmd = 0, tilt_cmd = 0;            ///< the servo commands now, 0..255
  bool heading_engaged = false;                ///< the heading controller drives the yaw
  bool heading_by_pan_limit = false;           ///< ... because pan is at a limit
  double heading_change_rad = 0;               ///< controller output (0 when not engaged)
  std::optional<double> heading_cmd_rad;       ///< yaw to hold; nullopt = leave it to the pilot
  std::uint64_t pan_version = 0, tilt_version = 0, heading_version = 0;
};

class Servoing {
 public:
  Servoing(const ControllerSet& controllers, ServoConfig config, double pan_cmd, double tilt_cmd);

  /// One tracking frame. `target_px`: the target centre in full-resolution pixels, or nullopt
  /// (lost / no selection). `vehicle_yaw_rad`: the vehicle's current heading (onboard state).
  ServoTick tick(std::optional<std::pair<double, double>> target_px, double vehicle_yaw_rad);

  void set_heading_enabled(bool on);
  bool heading_enabled() const { return config_.heading_enabled; }
  /// Forgets the error history (a new template) and the held heading.
  void reset();
  double pan_cmd() const { return pan_cmd_; }
  double tilt_cmd() const { return tilt_cmd_; }

 private:
  const ControllerSet& controllers_;
  ServoConfig config_;
  double pan_cmd_, tilt_cmd_;
  std::optional<std::pair<double, double>> last_err_;
  std::optional<double> heading_cmd_rad_;
};

}  // namespace vireo::control
