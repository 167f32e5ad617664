// The bar on the whole 60 s stereo-survey flight (1.5 to 9 m), seeds 1 and 2, and the
// same flight with the correspondence fit alone (no ICP refinement).
#include <gtest/gtest.h>

#include "io/sources.h"
#include "sim/source.h"
#include "stereo/survey.h"

namespace vireo::stereo::test {
namespace {

TEST(StereoSurvey, Full60sFlightMeetsTheBars) {
  auto s = sim::load_scenario("stereo-survey", VIREO_SCENARIO_DIR);
  ASSERT_TRUE(s.ok()) << s.error();
  for (std::uint64_t seed : {1, 2}) {
    const SurveyResult r = run_survey(*s, 60, seed);
    std::cout << "seed " << seed << ": " << summary(r) << "\n";
    ASSERT_EQ(r.frames, 900);
    EXPECT_GE(r.valid, 0.95 * r.frames);
    EXPECT_LE(r.height_rmse_m, 0.02 * r.mean_height_m);
    EXPECT_LE(r.end_drift_m, 0.02 * r.distance_m);
    EXPECT_LE(r.yaw_rmse_rad, geometry::rad(1));
  }
}

TEST(StereoSurvey, WithoutIcpRefinementTheCorrespondencesAloneAlsoMeetTheBars) {
  auto s = sim::load_scenario("stereo-survey", VIREO_SCENARIO_DIR);
  ASSERT_TRUE(s.ok()) << s.error();
  OdometryConfig c;
  c.refine_icp = false;
  const SurveyResult r = run_survey(*s, 60, 1, c);
  std::cout << "no ICP: " << summary(r) << "\n";
  EXPECT_GE(r.valid, 0.95 * r.frames);
  EXPECT_LE(r.end_drift_m, 0.02 * r.distance_m);
  EXPECT_LE(r.yaw_rmse_rad, geometry::rad(1));
}

}  // namespace
}  // namespace vireo::stereo::test
