// Issue 4's bar on a 30 s `manual` flight (roll +-25, pitch +-15, full yaw turns), 640x480 at
// 15 Hz, against truth: roll and pitch RMSE <= 0.5 deg, yaw RMSE <= 1.0 deg, >= 95% valid; also
// with recoloured frames (not our renderer's colours). The same figures: vireo-attitude-eval.
#include <gtest/gtest.h>

#include <cstdio>

#include "attitude/conditions.h"
#include "attitude/flight.h"

namespace vireo::attitude {
namespace {

class FlightBar : public ::testing::TestWithParam<std::string> {};

TEST_P(FlightBar, ManualFlightOf30sMeetsTheBar) {
  auto c = test::condition(GetParam());
  ASSERT_TRUE(c);
  c->duration_s = 30;
  const test::Figures f = test::run_flight(*c, VIREO_SCENARIO_DIR);
  std::printf("[ figures  ] %s\n", test::summary(*c, f).c_str());
  RecordProperty("roll_rmse_deg", std::to_string(f.roll_rmse_deg));
  RecordProperty("pitch_rmse_deg", std::to_string(f.pitch_rmse_deg));
  RecordProperty("yaw_rmse_deg", std::to_string(f.yaw_rmse_deg));
  ASSERT_EQ(f.frames, 450);
  EXPECT_GT(f.true_roll_max_deg, 20);
  EXPECT_GT(f.true_pitch_max_deg, 12);
  EXPECT_GT(f.true_yaw_span_deg, 300);  // a full turn
  EXPECT_LE(f.roll_rmse_deg, 0.5);
  EXPECT_LE(f.pitch_rmse_deg, 0.5);
  EXPECT_LE(f.yaw_rmse_deg, 1.0);
  EXPECT_GE(f.skyline_valid, 0.95 * f.frames);
  EXPECT_GE(f.compass_valid, 0.95 * f.frames);
}

INSTANTIATE_TEST_SUITE_P(Manual, FlightBar, ::testing::Values("default", "recoloured"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace vireo::attitude
