// The stereo estimators on a simulated flight against the simulator's truth: shared by the
// end-to-end tests and the vireo-stereo-survey tool (which prints the bars and can write
// a CSV for the docs' charts).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/scenario.h"
#include "stereo/odometry.h"

namespace vireo::stereo::test {

struct SurveyRow {
  std::int64_t stamp_ns = 0;
  bool valid = false;
  double height_m = 0, true_height_m = 0;  ///< left camera above the ground
  double body_height_m = 0, true_body_height_m = 0;
  double x_m = 0, y_m = 0, yaw_rad = 0;
  double true_x_m = 0, true_y_m = 0, true_yaw_rad = 0;
  int matched = 0, inliers = 0, motion_inliers = 0;
  double residual_px = 0;  ///< of the plane
  double noise_sigma = 0;  ///< estimated sensor noise of the pair, grey levels
  int smoothed = 0;        ///< smoothing kernel of the pair (0 = none, 3 or 5)
  float patch_sigma = 0;   ///< patch-texture threshold used
  int motion_matches = 0;  ///< temporal matches
  bool keyframe = false;
  std::string reason;
};

struct SurveyResult {
  std::vector<SurveyRow> rows;
  int frames = 0, valid = 0;
  double mean_height_m = 0;
  double height_rmse_m = 0;       ///< left camera height, valid frames
  double body_height_rmse_m = 0;  ///< body origin height, valid frames
  double distance_m = 0;          ///< horizontal path length flown (truth)
  double end_drift_m = 0;         ///< |(x, y) - truth| at the last frame
  double yaw_rmse_rad = 0;
  double max_yaw_err_rad = 0;
};

/// The scenario with only cam_left and cam_right rendering.
sim::Scenario stereo_only(sim::Scenario s);

/// Flies `scenario` for `duration_s` (seed `seed`) and runs StereoOdometry on every pair; the
/// pairs for which `blank(pair_index)` is true are fed as black images (a dropout).
SurveyResult run_survey(const sim::Scenario& scenario, double duration_s, std::uint64_t seed,
                        const OdometryConfig& config = {},
                        const std::function<bool(int)>& blank = {});

/// A one-line summary of the figures against the bars.
std::string summary(const SurveyResult& r);

}  // namespace vireo::stereo::test
