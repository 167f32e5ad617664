// End to end on the simulator: StereoOdometry on the stereo-survey flight against truth. The
// unit test flies the first 15 s (1.5 -> 3 -> 6 m, legs of 10 and 5 m, turns of 90 + 90 deg); the
// integration test (label integration) flies the 60 s bar.
#include <gtest/gtest.h>

#include "io/sources.h"
#include "stereo/survey.h"

namespace vireo::stereo::test {
namespace {

sim::Scenario survey() {
  auto s = io::load_scenario("stereo-survey", VIREO_SCENARIO_DIR);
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
  std::cout << summary(r) << "\n";
}

// Dropouts: 3 black pairs in a row every 2 s (as when the texture runs out). The frames after
// each one register against the last good keyframe, so the dropouts cost little drift; making
// each lost frame the keyframe at its extrapolated pose (max_lost_frames_on_key = 0) costs twice
// as much.
TEST(StereoSurvey, DropoutsKeepTheLastGoodKeyframe) {
  const auto dropout = [](int pair) { return pair > 15 && pair % 30 < 3; };
  const SurveyResult kept = run_survey(survey(), 15, 1, {}, dropout);
  OdometryConfig at_once;
  at_once.max_lost_frames_on_key = 0;
  const SurveyResult moved = run_survey(survey(), 15, 1, at_once, dropout);
  std::cout << "kept: " << summary(kept) << "\nmoved: " << summary(moved) << "\n";
  int lost = 0;
  for (const auto& row : kept.rows) lost += row.valid ? 0 : 1;
  EXPECT_GE(lost, 21);  // the dropouts happened (7 of 3 pairs) and were flagged
  EXPECT_LT(kept.end_drift_m, 0.02 * kept.distance_m);
  EXPECT_LT(kept.yaw_rmse_rad, geometry::rad(1));
  // Measured: 1.6 % against 3.3 % of the distance flown.
  EXPECT_LT(kept.end_drift_m, 0.7 * moved.end_drift_m);
}

}  // namespace
}  // namespace vireo::stereo::test
