/// @file
/// Closed-loop runs of the agent's tracking loop in the simulator, with truth. The harness runs
/// the product's own runtime::TrackingLoop (tracker, servoing with the platform geometry derived
/// from the camera's calibration, heading hand-over, latency compensation) on a
/// sim::SimulatorSource in lock-step, as `vireo-agent --source sim --speed max` does, with only
/// cam_track rendered. It plays the operator (selections and releases through the loop's command
/// interface, between frames, as the ground station's commands arrive) and watches each frame
/// through the loop's observer; it never repeats the loop's wiring.
///
/// The template is taken from the target's TRUE projection at a given time (a box around the
/// projected target), and every frame records what the tracker saw next to what was true: the
/// target's projection through the camera's true pose and the pinhole model. From those, the
/// figures of issue 7's bars: pixel error after lock (mean, std, RMS, max per axis, the paper's
/// Table 3) and the longest stretch without tracking.
///
/// Scripted events for the tests: release and re-select the template (the paper's deselect /
/// reselect), an occluder painted over the target in the frames (loss and re-acquisition), and
/// commands held back a few frames on their way to the platform (a loop running late).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/types.hpp>

#include "camera/pinhole.h"
#include "control/servoing.h"
#include "sim/scenario.h"
#include "sim/targets.h"
#include "tracking/tracker.h"

namespace vireo::closed_loop {

struct RunConfig {
  double duration_s = 20;
  double select_at_s = 0.2;  ///< the template is taken from the frame at this time
  /// The box: the projected target's extent grown by this factor, at least min_box_px a side.
  double box_scale = 1.5;
  double min_box_px = 32;
  bool heading_enabled = false;         ///< the operator's switch (control::ServoConfig)
  std::optional<double> release_at_s;   ///< release the template here ...
  std::optional<double> reselect_at_s;  ///< ... and select it again (true projection) here
  /// Paint the target's image region grey in the frames of [from, to) (an occluder).
  std::optional<std::pair<double, double>> occlude_s;
  /// A loop running late: the commands of frame k reach the platform at frame k + this (0: as
  /// the agent in lock-step, before the next frame).
  int latency_frames = 0;
  /// The loop's latency compensation (runtime::TrackingLoopConfig::latency_compensation): the
  /// servoing takes the platform's reported commands at each frame, as the agent does.
  bool compensate_latency = true;
  std::uint64_t seed = 0;  ///< 0: the scenario's
  /// Controller texts by slot; a missing slot is read from controllers_dir/<slot>.json.
  std::map<std::string, std::string> controller_json;
  std::filesystem::path controllers_dir;
};

/// One tracking-camera frame.
struct FrameRecord {
  double t_s = 0;
  tracking::TrackState state = tracking::TrackState::idle;
  bool selected = false;                ///< a template is held (after selection, before release)
  bool truth_valid = false;             ///< the target is in front of the camera
  double true_u_px = 0, true_v_px = 0;  ///< the target's true projection
  double trk_u_px = 0, trk_v_px = 0;    ///< the tracker's centre (valid while tracking)
  double err_u_px = 0, err_v_px = 0;    ///< true projection minus image centre
  double trk_err_u_px = 0, trk_err_v_px = 0;  ///< tracker centre minus image centre
  int features = 0;
  double match_score = 0;
  control::ServoTick tick;           ///< controller inputs, outputs, servo commands, heading
  double pan_rad = 0, tilt_rad = 0;  ///< the servos' true angles at the frame
  double yaw_rad = 0;                ///< the vehicle's true heading at the frame
};

struct AxisStats {
  double mean = 0, std = 0, rms = 0, max_abs = 0;
  int n = 0;
};
AxisStats axis_stats(const std::vector<double>& v);

/// How steadily one servo was driven (issue 12: chatter). A move or command change below
/// kNegligibleCnt (0.001 count, under 0.01 px of image motion) keeps the previous sign.
struct ServoStats {
  static constexpr double kNegligibleCnt = 1e-3;
  double move_sign_changes = 0;  ///< share of frames whose controller output reverses the sign
                                 ///< of the last non-negligible one
  double cmd_sign_changes = 0;   ///< the same for the command's change (output + feed-forward)
  double travel_cnt_per_s = 0;   ///< sum of |command change| per second
  double move_rms_cnt = 0;       ///< RMS of the controller output (counts/frame)
};

struct Metrics {
  std::optional<double> lock_s;    ///< the first tracked frame after the (first) selection
  AxisStats u, v;                  ///< true error after lock (frames with a template)
  AxisStats trk_u, trk_v;          ///< the tracker's error (tracked frames after lock)
  AxisStats drift_u, drift_v;      ///< tracker centre minus true projection (tracked frames)
  double rms_px = 0;               ///< sqrt(mean(err_u^2 + err_v^2)) after lock
  double max_px = 0;               ///< max |(err_u, err_v)| after lock
  double longest_untracked_s = 0;  ///< longest stretch not tracking while a template is held
  double tracked_fraction = 0;
  double heading_engaged_fraction = 0;
  double first_untracked_s = -1;  ///< start of the longest stretch
  ServoStats pan, tilt;           ///< frames with a template after lock
};

struct RunResult {
  std::string scenario;
  std::string error;      ///< why the run could not be made (bad scenario, selection rejected)
  std::string selection;  ///< the tracker's answer to the first selection
  std::vector<FrameRecord> frames;
  Metrics metrics;
};

/// A target's true image: the centre (the van's at half its height) and the bounding box of its
/// corners, through `cam` at the true pose `world_T_camera`; nullopt behind the camera.
struct TrueProjection {
  cv::Point2d centre_px;
  cv::Rect2d box_px;
};
std::optional<TrueProjection> true_projection(const sim::TargetState& target,
                                              const camera::PinholeCamera& cam,
                                              const geometry::Pose& world_T_camera);

/// Whether the operator's heading switch is on for this scenario by default (the tool's
/// `--heading auto`): see docs/tracking-and-control.md, "Heading hand-over".
bool heading_by_default(const sim::Scenario& scenario);

/// Runs `scenario` in closed loop. Never throws for expected failures: see RunResult::error.
RunResult run(const sim::Scenario& scenario, const RunConfig& config);

/// Metrics over frames with t in [from_s, to_s) (the whole run by default).
Metrics measure(const std::vector<FrameRecord>& frames, double from_s = 0, double to_s = 1e300);

/// The Table 3 block ("| err_u_px | mean | std | RMS | max |") for one run, markdown.
std::string table(const RunResult& r);
/// Per-frame CSV (header + rows).
std::string csv(const RunResult& r);

}  // namespace vireo::closed_loop
