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

}  // namespace
}  // namespace vireo::stereo::test
