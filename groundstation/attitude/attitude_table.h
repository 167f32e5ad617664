/// @file
/// The numbers beside the attitude charts: per axis, the error of the vision line against the
/// onboard IMU/EKF line and against the truth line over the visible window (gscharts::error_stats,
/// the paper's Table 2 live), and how many of the window's frames gave an estimate. Pure code on
/// the chart buffers; no widgets.
#pragma once

#include <QString>

#include <array>
#include <cstddef>
#include <deque>
#include <optional>

#include "charts/error_stats.h"
#include "charts/rolling_series.h"

namespace vireo::gsattitude {

enum class Axis { roll = 0, pitch, yaw };
inline constexpr int kAxes = 3;

struct AxisErrors {
  std::optional<gscharts::ErrorStats> vs_onboard;  ///< vision - onboard, degrees
  std::optional<gscharts::ErrorStats> vs_truth;    ///< vision - truth, degrees
};

/// One attitude estimate's verdict, at chart time `t_s`.
struct FrameMark {
  double t_s = 0;
  bool valid = false;      ///< roll and pitch are an estimate
  bool yaw_valid = false;  ///< yaw is an estimate
};

struct AttitudeTable {
  std::array<AxisErrors, kAxes> axes;
  std::size_t frames = 0;            ///< estimates received with t_s in the window
  std::size_t valid_frames = 0;      ///< of those, valid (roll and pitch)
  std::size_t yaw_valid_frames = 0;  ///< of those, yaw_valid
  QString last_reason;               ///< reason of the newest frame that was not fully valid
  double last_reason_t_s = 0;        ///< its chart time
  bool last_frame_valid = true;      ///< the newest frame had roll, pitch and yaw

  double validPercent() const { return frames ? 100.0 * valid_frames / frames : 0; }
  double yawValidPercent() const { return frames ? 100.0 * yaw_valid_frames / frames : 0; }
  const AxisErrors& axis(Axis a) const { return axes[static_cast<int>(a)]; }
};

/// `value` of `series` linearly interpolated at `t_s`; nullopt outside its time span or when
/// the points around `t_s` are more than `max_gap_s` apart.
std::optional<double> value_at(const gscharts::RollingSeries& series, double t_s, double max_gap_s);

/// The error figures of one axis: `vision` against `onboard` and `truth` (any may be null: no
/// line yet) over t >= `t_min_s`. `angle`: differences are taken modulo one turn (yaw).
AxisErrors axis_errors(const gscharts::RollingSeries* vision,
                       const gscharts::RollingSeries* onboard, const gscharts::RollingSeries* truth,
                       double t_min_s, double max_gap_s, bool angle);

/// Counts the frames of `marks` with t_s >= `t_min_s` into `table` (frames, valid, yaw_valid).
void count_frames(const std::deque<FrameMark>& marks, double t_min_s, AttitudeTable& table);

}  // namespace vireo::gsattitude
