// Issue 13, part 2: stereo motion at low height over sparse texture. The stereo-survey-sparse
// flight goes down to 2 m over fields whose fine detail has a quarter of its usual contrast, so
// the image moves fastest where the fewest corners are. Bars: motion valid on >= 98 % of the
// pairs, end drift <= 1 % of the path, height RMSE <= 0.5 % of the mean height. With the
// settings before issue 13 (OdometryConfig::sparse_corners()) it fails: 98.3 % valid, 6.3 %
// drift, 0.57 % height RMSE; the defaults meet them. The same flight through the agent:
// tests/agent/sparse_stereo_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>

#include "io/sources.h"
#include "sim/source.h"
#include "stereo/survey.h"

namespace vireo::stereo::test {
namespace {

TEST(StereoSurveySparse, LowAltitudeOverSparseTextureMeetsTheBars) {
  auto s = sim::load_scenario("stereo-survey-sparse", VIREO_SCENARIO_DIR);
  ASSERT_TRUE(s.ok()) << s.error();
  const SurveyResult r = run_survey(*s, 60, 1);
  std::cout << summary(r) << "\n";
  ASSERT_EQ(r.frames, 900);
  EXPECT_GT(r.distance_m, 40);  // it did fly
  double low_m = 1e9;
  for (const auto& row : r.rows) low_m = std::min(low_m, row.true_body_height_m);
  EXPECT_LT(low_m, 2.2);  // and it did go down to 2 m
  EXPECT_GE(r.valid, 0.98 * r.frames) << summary(r);
  EXPECT_LE(r.end_drift_m, 0.01 * r.distance_m) << summary(r);
  EXPECT_LE(r.height_rmse_m, 0.005 * r.mean_height_m) << summary(r);
  EXPECT_LE(r.yaw_rmse_rad, geometry::rad(1)) << summary(r);
  for (const auto& row : r.rows)
    if (!row.valid) {
      EXPECT_FALSE(row.reason.empty()) << row.stamp_ns;
    }
}

}  // namespace
}  // namespace vireo::stereo::test
