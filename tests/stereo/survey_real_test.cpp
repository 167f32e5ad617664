// Issue 19, step 2: stereo height and motion under real camera conditions. stereo-survey-real is
// the stereo-survey flight with auto-exposure and +-25 % swings shared by the pair, 5 ms of motion
// blur, cos4 vignetting, read + shot noise (sigma 6 per channel at grey 100, about 4 in grey) and
// a right camera 12 % darker. Bars: height RMSE <= 1 % of the mean height, end drift <= 2 % of
// the path, yaw RMSE <= 1 deg, motion valid on >= 95 % of the pairs. Before the noise handling
// (agent/stereo/noise.h) the first 30 s gave 88.9 % valid, 6.96 % drift, 0.45 deg yaw RMSE;
// with it 100 %, 0.26 %, 0.25 deg (seed 1, the seed the settings were chosen on).
//
// This runs the simulator and StereoOdometry with its default configuration (the one the agent's
// stereo loop constructs), not the agent process; the same flight through vireo-agent and
// vireo-score is in docs/simulator.md ("After").
#include <gtest/gtest.h>

#include "io/sources.h"
#include "sim/source.h"
#include "stereo/survey.h"

namespace vireo::stereo::test {
namespace {

sim::Scenario real_survey() {
  auto s = sim::load_scenario("stereo-survey-real", VIREO_SCENARIO_DIR);
  if (!s.ok()) ADD_FAILURE() << s.error();
  return s.ok() ? *s : sim::default_scenario();
}

void expect_issue19_bars(const SurveyResult& r, int frames) {
  ASSERT_EQ(r.frames, frames);
  EXPECT_GT(r.distance_m, 30);  // it did fly
  EXPECT_GE(r.valid, 0.95 * r.frames) << summary(r);
  EXPECT_LE(r.height_rmse_m, 0.01 * r.mean_height_m) << summary(r);
  EXPECT_LE(r.body_height_rmse_m, 0.01 * r.mean_height_m) << summary(r);
  EXPECT_LE(r.end_drift_m, 0.02 * r.distance_m) << summary(r);
  EXPECT_LE(r.yaw_rmse_rad, geometry::rad(1)) << summary(r);
  for (const auto& row : r.rows)
    if (!row.valid) {
      EXPECT_FALSE(row.reason.empty()) << row.stamp_ns;
    }
}

TEST(StereoSurveyReal, First30sUnderRealCamerasMeetTheBars) {
  const SurveyResult r = run_survey(real_survey(), 30, 1);
  std::cout << summary(r) << "\n";
  expect_issue19_bars(r, 450);
  // The noise handling was on: the pairs were measured noisy and smoothed.
  int smoothed = 0;
  for (const auto& row : r.rows) smoothed += row.smoothed > 0 ? 1 : 0;
  EXPECT_GE(smoothed, 0.95 * r.frames);
}

}  // namespace
}  // namespace vireo::stereo::test
