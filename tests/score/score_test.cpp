// vireo::score: estimates against a state stream, with known errors, and the CSV readers' errors.
#include "score/score.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "geometry/frames.h"

namespace vireo::score {
namespace {

using geometry::rad;

// A vehicle turning at 10 deg/s while flying north at 2 m/s at 5 m, sampled at 100 Hz.
std::vector<sensor::StateSample> turning_flight(double seconds) {
  std::vector<sensor::StateSample> out;
  for (int k = 0; k <= static_cast<int>(seconds * 100); ++k) {
    const double t = k / 100.0;
    sensor::StateSample s;
    s.stamp_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    s.world_p_m = {2 * t, 0, -5};
    s.world_q_body = geometry::Quat(geometry::rotation_from_euler({0.1, -0.05, rad(170 + 10 * t)}));
    out.push_back(s);
  }
  return out;
}

TEST(Score, AttitudeErrorsAreTheOffsetsAddedAndYawIsRelativeAcrossTheWrap) {
  const auto states = turning_flight(4);
  std::vector<AttitudeRow> rows;
  for (int k = 0; k < 60; ++k) {
    const double t = k / 15.0;
    AttitudeRow r;
    r.stamp_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    r.roll_rad = 0.1 + rad(k % 2 ? 0.3 : -0.3);  // +-0.3 deg: RMSE 0.3, mean 0
    r.pitch_rad = -0.05 + rad(0.2);              // bias 0.2 deg
    r.yaw_rad = rad(10 * t) + rad(0.5);          // relative yaw, offset 0.5 deg from frame 0 on
    if (k == 0) r.yaw_rad = 0;
    r.roll_pitch_valid = r.yaw_valid = true;
    rows.push_back(r);
  }
  rows[7].roll_pitch_valid = false;
  rows[7].roll_rad = 99;  // invalid rows are not scored
  const AttitudeScore s = score_attitude(rows, states);
  EXPECT_EQ(s.rows, 60);
  EXPECT_EQ(s.valid_roll_pitch, 59);
  EXPECT_NEAR(s.roll_deg.rmse, 0.3, 1e-6);
  EXPECT_NEAR(s.pitch_deg.mean, 0.2, 1e-6);
  EXPECT_NEAR(s.pitch_deg.rmse, 0.2, 1e-6);
  // The truth yaw crosses +-180 deg at t = 1 s; the relative error stays 0.5 deg after frame 0.
  EXPECT_NEAR(s.yaw_deg.max_abs, 0.5, 1e-6);
  EXPECT_NEAR(s.yaw_deg.rmse, 0.5 * std::sqrt(59.0 / 60.0), 1e-6);
}

TEST(Score, StereoHeightPositionInTheFirstHeadingFrameAndDrift) {
  const auto states = turning_flight(4);
  std::vector<StereoRow> rows;
  const double yaw0 = rad(170);
  for (int k = 0; k < 60; ++k) {
    const double t = k / 15.0;
    StereoRow r;
    r.stamp_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    r.height_m = 5 * 1.01;  // 1 % high
    // North 2t in the first frame's heading frame (yaw 170 deg): x = 2t cos(170), y = -2t sin(170).
    r.x_m = 2 * t * std::cos(yaw0) + 0.01 * k;
    r.y_m = -2 * t * std::sin(yaw0);
    r.yaw_rad = rad(10 * t);
    r.height_valid = r.motion_valid = true;
    rows.push_back(r);
  }
  const StereoScore s = score_stereo(rows, states);
  EXPECT_EQ(s.valid_height, 60);
  EXPECT_NEAR(s.height_m.rmse, 0.05, 1e-9);
  EXPECT_NEAR(s.mean_height_m, 5, 1e-9);
  EXPECT_NEAR(s.y_m.max_abs, 0, 1e-9);
  EXPECT_NEAR(s.x_m.max_abs, 0.59, 1e-9);
  EXPECT_NEAR(s.end_drift_m, 0.59, 1e-9);
  EXPECT_NEAR(s.distance_flown_m, 2 * 59 / 15.0, 1e-6);
  EXPECT_NEAR(s.yaw_deg.max_abs, 0, 1e-6);
}

TEST(Score, CsvErrorsNameFileLineAndField) {
  const auto dir = std::filesystem::temp_directory_path() / "vireo-score-test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "attitude.csv").string();
  std::ofstream(path) << "timestamp_ns,roll_rad,pitch_rad,yaw_rad,valid\n"
                         "0,0.1,0.2,0,1\n"
                         "66666667,0.1,x,0,1\n";
  auto r = read_attitude_csv(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), path + ":3: field 'pitch_rad': 'x' is not a number");
  std::ofstream(path) << "timestamp_ns,roll_rad,yaw_rad,valid\n";
  r = read_attitude_csv(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), path + ":1: no column 'pitch_rad'");
  std::ofstream(path) << "timestamp_ns,roll_rad,pitch_rad,yaw_rad,valid\n0,nan,nan,nan,0\n";
  r = read_attitude_csv(path);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_FALSE((*r)[0].roll_pitch_valid);
  EXPECT_FALSE(read_stereo_csv((dir / "missing.csv").string()).ok());
  std::filesystem::remove_all(dir);
}

// nan, inf, 1e30 or -1 as an int64 stamp would be undefined or meaningless: refused by name.
TEST(Score, TimestampsMustBeIntegersOfNs) {
  const auto dir = std::filesystem::temp_directory_path() / "vireo-score-stamps";
  std::filesystem::create_directories(dir);
  const auto attitude = (dir / "attitude.csv").string();
  const auto stereo = (dir / "stereo.csv").string();
  for (const std::string bad :
       {"nan", "inf", "-inf", "1e30", "9223372036854775808", "-1", "1.5", ""}) {
    std::ofstream(attitude) << "timestamp_ns,roll_rad,pitch_rad,yaw_rad,valid\n"
                               "0,0.1,0.2,0,1\n"
                            << bad << ",0.1,0.2,0,1\n";
    auto a = read_attitude_csv(attitude);
    ASSERT_FALSE(a.ok()) << bad;
    EXPECT_EQ(a.error(), attitude + ":3: field 'timestamp_ns': '" + bad +
                             "' is not a time (an integer of ns, 0 or more)");
    std::ofstream(stereo) << "timestamp_ns,height_m,x_m,y_m,yaw_rad,valid\n"
                          << bad << ",5,0,0,0,1\n";
    auto s = read_stereo_csv(stereo);
    ASSERT_FALSE(s.ok()) << bad;
    EXPECT_EQ(s.error(), stereo + ":2: field 'timestamp_ns': '" + bad +
                             "' is not a time (an integer of ns, 0 or more)");
  }
  std::ofstream(attitude) << "timestamp_ns,roll_rad,pitch_rad,yaw_rad,valid\n"
                             "9223372036854775807,0.1,0.2,0,1\n";
  auto a = read_attitude_csv(attitude);
  ASSERT_TRUE(a.ok()) << a.error();
  EXPECT_EQ((*a)[0].stamp_ns, INT64_MAX);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vireo::score
