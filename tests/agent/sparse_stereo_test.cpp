// Issue 13, part 2, through the product: the real vireo-agent flies stereo-survey-sparse (60 s,
// down to 2 m over sparse texture) in lock-step, records the dataset and its estimates, and the
// vireo-score library scores stereo.csv against the recorded truth. Bars: motion valid on
// >= 98 % of the pairs, end drift <= 1 % of the path, height RMSE <= 0.5 % of the mean height.
// The same flight on StereoOdometry alone: tests/stereo/survey_sparse_test.cpp.
#include <gtest/gtest.h>

#include <cstdio>

#include "agent_process.h"
#include "io/dataset.h"
#include "score/score.h"

namespace vireo::testing {
namespace {

TEST(SparseStereoThroughTheAgent, LowAltitudeOverSparseTextureMeetsTheBars) {
  TempDir dir;
  const RunResult run =
      run_agent({"--no-link", "--source", "sim", "--scenario", "stereo-survey-sparse", "--duration",
                 "60", "--speed", "max", "--record-dataset", (dir / "dataset").string(),
                 "--estimates", (dir / "estimates").string()},
                std::chrono::minutes(10));
  ASSERT_EQ(run.exit_code, 0) << run.err;

  const auto rows = score::read_stereo_csv((dir / "estimates" / "stereo.csv").string());
  ASSERT_TRUE(rows) << rows.error();
  auto data = io::DatasetReader::open(dir / "dataset");
  ASSERT_TRUE(data) << data.error();
  std::vector<sensor::StateSample> truth;
  for (const auto& t : data->truth()) truth.push_back(t);
  ASSERT_FALSE(truth.empty());

  const score::StereoScore s = score::score_stereo(*rows, truth);
  const double height_pct = 100 * s.height_m.rmse / s.mean_height_m;
  const double drift_pct = 100 * s.end_drift_m / s.distance_flown_m;
  std::printf(
      "sparse survey through the agent, %d pairs: motion valid %.1f %%, height RMSE %.2f %% of "
      "%.2f m, end drift %.3f m = %.2f %% of %.2f m, yaw RMSE %.3f deg\n",
      s.rows, 100.0 * s.valid_motion / s.rows, height_pct, s.mean_height_m, s.end_drift_m,
      drift_pct, s.distance_flown_m, s.yaw_deg.rmse);
  EXPECT_GE(s.rows, 899);
  EXPECT_GT(s.distance_flown_m, 40);  // it did fly
  EXPECT_GE(s.valid_motion, 0.98 * s.rows);
  EXPECT_LE(drift_pct, 1.0);
  EXPECT_LE(height_pct, 0.5);
  EXPECT_LE(s.yaw_deg.rmse, 1.0);
}

}  // namespace
}  // namespace vireo::testing
