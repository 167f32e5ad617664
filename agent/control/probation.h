/// @file
/// Probation of a controller version the operator just applied (issue 16): for a window after
/// the swap the agent watches what the new version does, and rolls the slot back by itself when
/// a limit is crossed, so a bad tuning sent from the ground costs seconds of poor tracking, not
/// the target or the vehicle. The limits:
/// - the target is lost (it was tracked or coasting after the swap, then the tracker lost it);
/// - the controller's error input, RMS over the window so far, is above a bound (judged once
///   `kMinEvidenceS` of tracked samples exist, so a single bad frame does not decide): a
///   controller that oscillates or trails;
/// - the error input's magnitude is above a peak bound on `kPeakTicks` tracked ticks in a row: a
///   controller that runs away (a flipped sign drives the error from a few pixels to the image
///   edge within half a second, long before any RMS over the window notices);
/// - the link to the ground station is lost (nobody could correct a bad version then).
/// When the window passes with no limit crossed, the version is kept.
///
/// Pure: time comes in as arguments (steady-clock nanoseconds), nothing here touches a slot;
/// the runtime (runtime/probation_watch.h) rolls back on a verdict. Not thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace vireo::control {

struct ProbationLimits {
  double window_s = 10;           ///< 0 = no probation: kept at once
  double max_error_rms_px = 120;  ///< 0 = no RMS limit
  double max_error_px = 80;       ///< 0 = no peak limit
  bool on_target_lost = true;
  bool on_link_lost = true;
};

/// What the target did on one controller tick, as the tracker reports it (TrackingState.state).
enum class TargetState { idle = 0, tracking = 1, coasting = 2, lost = 3 };

struct ProbationVerdict {
  bool keep = true;
  std::string reason;         ///< why it was rolled back, or what the window saw when kept
  double error_rms_px = 0;    ///< over the tracked samples of the window
  std::uint32_t samples = 0;  ///< tracked samples judged
};

class Probation {
 public:
  /// Tracked time needed before the error limit is judged.
  static constexpr double kMinEvidenceS = 1.0;
  /// Tracked ticks in a row above the peak bound that roll back (one could be a tracker jump).
  static constexpr int kPeakTicks = 2;

  Probation(ProbationLimits limits, std::int64_t start_ns);

  /// One controller tick: the target's state and the slot's error input (px; pan: err_u, tilt:
  /// err_v, heading: the bearing). Ignored once decided or past the window.
  void observe_tick(std::int64_t now_ns, TargetState target, double error_px);
  /// Whether any ground station is heard now.
  void observe_link(std::int64_t now_ns, bool alive);

  /// The verdict, once there is one (a crossed limit at once, else when the window has passed at
  /// `now_ns`); it never changes after.
  const std::optional<ProbationVerdict>& verdict(std::int64_t now_ns);

  double time_left_s(std::int64_t now_ns) const;
  double error_rms_px() const;
  std::uint32_t samples() const { return samples_; }
  const ProbationLimits& limits() const { return limits_; }

 private:
  void decide(bool keep, std::string reason);
  bool within_window(std::int64_t now_ns) const;

  ProbationLimits limits_;
  std::int64_t start_ns_;
  std::int64_t first_tracked_ns_ = -1;
  bool seen_target_ = false;  ///< tracked or coasting since the swap
  double sum_sq_px2_ = 0;
  int above_peak_ticks_ = 0;
  std::uint32_t samples_ = 0;
  std::optional<ProbationVerdict> verdict_;
};

}  // namespace vireo::control
