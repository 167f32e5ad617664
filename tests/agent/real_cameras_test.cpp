// Issue 19 through the product: the real vireo-agent flies the real-camera scenarios (auto-exposure
// with ±25 % swings, motion blur, vignetting, sensor noise, a right camera 12 % darker, a JPEG
// link) in lock-step, records the dataset and its estimates, and the vireo-score library scores
// them against the recorded truth at the bars. Seed 2: the stereo's noise handling was
// tuned on seed 1 (docs/simulator.md, "After"), so these runs are held out. The same stereo flight
// on StereoOdometry alone: tests/stereo/survey_real_test.cpp (seed 1).
#include <gtest/gtest.h>

#include <cstdio>

#include "agent_process.h"
#include "io/dataset.h"
#include "score/score.h"

namespace vireo::testing {
namespace {

struct Flight {
  TempDir dir;
  std::vector<sensor::StateSample> truth;
};

// Flies `scenario` for `duration` s with seed 2; empty truth (and a failure) when it did not.
void fly(Flight& f, const std::string& scenario, const std::string& duration) {
  const RunResult run =
      run_agent({"--no-link", "--source", "sim", "--scenario", scenario, "--seed", "2",
                 "--duration", duration, "--speed", "max", "--record-dataset",
                 (f.dir / "dataset").string(), "--estimates", (f.dir / "estimates").string()},
                std::chrono::minutes(10));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  auto data = io::DatasetReader::open(f.dir / "dataset");
  ASSERT_TRUE(data) << data.error();
  for (const auto& t : data->truth()) f.truth.push_back(t);
  ASSERT_FALSE(f.truth.empty());
}

TEST(RealCamerasThroughTheAgent, StereoSurveyMeetsTheBars) {
  Flight f;
  ASSERT_NO_FATAL_FAILURE(fly(f, "stereo-survey-real", "30"));
  const auto rows = score::read_stereo_csv((f.dir / "estimates" / "stereo.csv").string());
  ASSERT_TRUE(rows) << rows.error();
  const score::StereoScore s = score::score_stereo(*rows, f.truth);
  const double height_pct = 100 * s.height_m.rmse / s.mean_height_m;
  const double drift_pct = 100 * s.end_drift_m / s.distance_flown_m;
  std::printf(
      "stereo-survey-real seed 2 through the agent, %d pairs: height valid %.1f %%, motion valid "
      "%.1f %%, height RMSE %.2f %% of %.2f m, end drift %.3f m = %.2f %% of %.2f m, yaw RMSE "
      "%.3f deg\n",
      s.rows, 100.0 * s.valid_height / s.rows, 100.0 * s.valid_motion / s.rows, height_pct,
      s.mean_height_m, s.end_drift_m, drift_pct, s.distance_flown_m, s.yaw_deg.rmse);
  EXPECT_GE(s.rows, 449);
  EXPECT_GT(s.distance_flown_m, 20);  // it did fly
  EXPECT_LE(height_pct, 1.0);
  EXPECT_LE(drift_pct, 2.0);
  EXPECT_LE(s.yaw_deg.rmse, 1.0);
  EXPECT_GE(s.valid_motion, 0.95 * s.rows);
}

TEST(RealCamerasThroughTheAgent, OmniAttitudeOnTheManualFlightMeetsTheBars) {
  Flight f;
  ASSERT_NO_FATAL_FAILURE(fly(f, "manual-real", "30"));
  const auto rows = score::read_attitude_csv((f.dir / "estimates" / "attitude.csv").string());
  ASSERT_TRUE(rows) << rows.error();
  const score::AttitudeScore s = score::score_attitude(*rows, f.truth);
  std::printf(
      "manual-real seed 2 through the agent, %d frames: roll/pitch valid %.1f %%, yaw valid "
      "%.1f %%, RMSE roll %.3f, pitch %.3f, yaw %.3f deg\n",
      s.rows, 100.0 * s.valid_roll_pitch / s.rows, 100.0 * s.valid_yaw / s.rows, s.roll_deg.rmse,
      s.pitch_deg.rmse, s.yaw_deg.rmse);
  EXPECT_GE(s.rows, 449);
  EXPECT_LE(s.roll_deg.rmse, 0.2);
  EXPECT_LE(s.pitch_deg.rmse, 0.2);
  EXPECT_LE(s.yaw_deg.rmse, 0.5);
  EXPECT_GE(s.valid_roll_pitch, 0.95 * s.rows);
  EXPECT_GE(s.valid_yaw, 0.95 * s.rows);
}

}  // namespace
}  // namespace vireo::testing
