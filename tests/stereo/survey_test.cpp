// End to end on the simulator: StereoOdometry on the stereo-survey flight against truth. The
// unit test flies the first 15 s (1.5 -> 3 -> 6 m, legs of 10 and 5 m, turns of 90 + 90 deg); the
// integration test (label integration) flies the 60 s bar.
#include <gtest/gtest.h>

#include "io/sources.h"
#include "sim/source.h"
#include "stereo/survey.h"

namespace vireo::stereo::test {
namespace {

sim::Scenario survey() {
  auto s = sim::load_scenario("stereo-survey", VIREO_SCENARIO_DIR);
  if (!s.ok()) ADD_FAILURE() << s.error();
  return s.ok() ? *s : sim::default_scenario();
}

void expect_bars(const SurveyResult& r, double duration_s) {
  ASSERT_EQ(r.frames, static_cast<int>(duration_s * 15));
  EXPECT_GE(r.valid, 0.95 * r.frames) << summary(r);
  EXPECT_LE(r.height_rmse_m, 0.02 * r.mean_height_m) << summary(r);
  EXPECT_LE(r.body_height_rmse_m, 0.02 * r.mean_height_m) << summary(r);
  EXPECT_LE(r.end_drift_m, 0.02 * r.distance_m) << summary(r);
  EXPECT_LE(r.yaw_rmse_rad, geometry::rad(1)) << summary(r);
  // Every invalid frame says why.
  for (const auto& row : r.rows)
    if (!row.valid) {
      EXPECT_FALSE(row.reason.empty()) << row.stamp_ns;
    }
}

TEST(StereoSurvey, First15sMeetTheBars) {
  const SurveyResult r = run_survey(survey(), 15, 1);
  expect_bars(r, 15);
  EXPECT_GT(r.distance_m, 15);  // it did fly
  // The vehicle turned (90 deg, then on towards 180) and the estimate followed.
  EXPECT_GT(std::abs(r.rows.back().true_yaw_rad), geometry::rad(90));
  EXPECT_NEAR(r.rows.back().yaw_rad, r.rows.back().true_yaw_rad, geometry::rad(1));
  // Clean frames are used as they are (issue 19's noise handling stays off: noise <= 2.04 grey
  // levels here, the threshold is 3), so the clean figures are those from before it.
  for (const auto& row : r.rows) {
    EXPECT_EQ(row.smoothed, 0) << row.stamp_ns << ": noise " << row.noise_sigma;
    EXPECT_EQ(row.patch_sigma, 3.0f) << row.stamp_ns;
  }
  std::cout << summary(r) << "\n";
}

// Dropouts: 3 black pairs in a row every 2 s (as when the texture runs out). The frames after
// each one register against the last good keyframe, so the dropouts cost little drift; making
// each lost frame the keyframe at its extrapolated pose (max_lost_frames_on_key = 0) costs more.
struct DropoutRun {
  SurveyResult kept, moved;
};

DropoutRun fly_with_dropouts(OdometryConfig config) {
  const auto dropout = [](int pair) { return pair > 15 && pair % 30 < 3; };
  DropoutRun out;
  out.kept = run_survey(survey(), 15, 1, config, dropout);
  config.max_lost_frames_on_key = 0;
  out.moved = run_survey(survey(), 15, 1, config, dropout);
  std::cout << "kept: " << summary(out.kept) << "\nmoved: " << summary(out.moved) << "\n";
  int lost = 0;
  for (const auto& row : out.kept.rows) lost += row.valid ? 0 : 1;
  EXPECT_GE(lost, 21);  // the dropouts happened (7 of 3 pairs) and were flagged
  EXPECT_LT(out.kept.end_drift_m, 0.02 * out.kept.distance_m);
  EXPECT_LT(out.kept.yaw_rmse_rad, geometry::rad(1));
  return out;
}

// With sparse corners (the settings before issue 13) each keyframe is matched by few corners, so
// where it sits decides the drift. Measured: 1.6 % against 3.3 % of the distance flown.
TEST(StereoSurvey, DropoutsKeepTheLastGoodKeyframe) {
  const DropoutRun r = fly_with_dropouts(OdometryConfig::sparse_corners());
  EXPECT_LT(r.kept.end_drift_m, 0.7 * r.moved.end_drift_m);
}

// With the dense default corners either keyframe holds position (1.60 % against 1.75 %); keeping
// the last good one shows in the heading: measured yaw RMSE 0.28 deg against 0.83 deg.
TEST(StereoSurvey, DropoutsKeepTheLastGoodKeyframeWithTheDefaults) {
  const DropoutRun r = fly_with_dropouts({});
  EXPECT_LE(r.kept.end_drift_m, r.moved.end_drift_m);
  EXPECT_LT(r.kept.yaw_rmse_rad, 0.5 * r.moved.yaw_rmse_rad);
  EXPECT_GE(r.kept.valid, r.moved.valid);
}

}  // namespace
}  // namespace vireo::stereo::test
