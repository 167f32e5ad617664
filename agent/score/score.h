/// @file
/// Scoring the agent's estimates (`--estimates DIR`: attitude.csv, stereo.csv) against a state
/// stream — the truth or the onboard IMU/EKF state of a dataset (design.md §5: accuracy is
/// reported against both). Pure: rows and samples in, figures out.
///
/// Alignment: each estimate row is compared with the state at its timestamp (linear
/// interpolation of position, slerp of attitude between the two nearest samples). Relative
/// quantities (compass yaw; stereo x, y, yaw) are compared with the state's change since the
/// first valid estimate, in that first state's level heading frame (design.md §3.1).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/result.h"
#include "sensor/samples.h"

namespace vireo::score {

struct AttitudeRow {
  std::int64_t stamp_ns = 0;
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
  bool roll_pitch_valid = false, yaw_valid = false;
};

struct StereoRow {
  std::int64_t stamp_ns = 0;
  double height_m = 0, x_m = 0, y_m = 0, yaw_rad = 0;
  bool height_valid = false, motion_valid = false;
};

/// Reads attitude.csv / stereo.csv as the agent writes them; errors name file, line and field.
base::Result<std::vector<AttitudeRow>, std::string> read_attitude_csv(const std::string& path);
base::Result<std::vector<StereoRow>, std::string> read_stereo_csv(const std::string& path);

/// Error statistics of one quantity (estimate minus reference).
struct Stats {
  int n = 0;
  double mean = 0, rmse = 0, max_abs = 0;
  double mse() const { return rmse * rmse; }
};

struct AttitudeScore {
  int rows = 0, valid_roll_pitch = 0, valid_yaw = 0;
  Stats roll_deg, pitch_deg, yaw_deg;
};

struct StereoScore {
  int rows = 0, valid_height = 0, valid_motion = 0;
  Stats height_m;
  double mean_height_m = 0;
  Stats x_m, y_m, yaw_deg;
  double distance_flown_m = 0;  ///< reference path length over the scored rows
  double end_drift_m = 0;       ///< |estimated - reference| horizontal position at the last row
};

/// Preconditions: `states` sorted by stamp, non-empty. Rows outside the states' span are skipped.
AttitudeScore score_attitude(const std::vector<AttitudeRow>& rows,
                             const std::vector<sensor::StateSample>& states);
/// The ground is the plane z = 0 of the world (the simulator's); height reference = -p_z.
StereoScore score_stereo(const std::vector<StereoRow>& rows,
                         const std::vector<sensor::StateSample>& states);

}  // namespace vireo::score
