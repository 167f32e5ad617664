// Issues 4 and 5's bars on images from another renderer: a short simulated flight is recorded,
// its omni or stereo cameras are re-rendered by POV-Ray (vireo-povray-dataset), the real agent
// replays the new dataset, and the estimates are scored against the truth (the vireo-score
// library). 8 s flights, every frame rendered, to keep each test under 2 minutes on 2 cores; the
// full-length runs are tests/povray/full_run.sh (docs/other-renderer.md).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "io/dataset.h"
#include "povray/pov_render.h"
#include "score/score.h"

namespace {

using namespace vireo;
namespace fs = std::filesystem;

constexpr double kFlightSeconds = 8;

struct Replayed {
  fs::path dataset, estimates;
};

// Runs one program of the pipeline; its output goes to `dir`/`log_name`.
void run(const std::vector<std::string>& argv, const fs::path& dir, const std::string& log_name) {
  const fs::path log = dir / log_name;
  const std::optional<int> rc = povray::run_process(argv, dir, log);
  ASSERT_TRUE(rc) << argv[0] << ": cannot start";
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  ASSERT_EQ(*rc, 0) << argv[0] << " failed; " << log << ":\n" << text.str();
}

// Record (simulator) -> render (POV-Ray) -> replay (agent). Empty paths on failure.
Replayed record_render_replay(const std::string& name, const std::string& scenario,
                              const std::string& cameras) {
  if (!povray::find_povray()) {
    ADD_FAILURE() << "povray is not installed: run ./vireo setup (Debian package povray); the "
                     "POV-Ray bars cannot be measured without it";
    return {};
  }
  const fs::path dir = fs::temp_directory_path() / ("vireo-povray-bars-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string seconds = std::to_string(static_cast<int>(kFlightSeconds));
  Replayed r{dir / "povray", dir / "estimates"};
  run({VIREO_AGENT_PATH, "--no-link", "--source", "sim", "--scenario", scenario, "--duration",
       seconds, "--speed", "max", "--record-dataset", (dir / "sim").string()},
      dir, "record.log");
  if (::testing::Test::HasFatalFailure()) return {};
  const auto t0 = std::chrono::steady_clock::now();
  run({VIREO_POVRAY_DATASET_PATH, "--in", (dir / "sim").string(), "--out", r.dataset.string(),
       "--cameras", cameras, "--jobs", "2", "--stereo-supersample", "1", "--photos",
       VIREO_OPENCV_DOC_DATA},
      dir, "render.log");
  if (::testing::Test::HasFatalFailure()) return {};
  std::printf("%s: POV-Ray rendered %s in %.0f s\n", name.c_str(), cameras.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  run({VIREO_AGENT_PATH, "--no-link", "--source", "dataset:" + r.dataset.string(), "--speed", "max",
       "--estimates", r.estimates.string()},
      dir, "replay.log");
  if (::testing::Test::HasFatalFailure()) return {};
  return r;
}

std::vector<sensor::StateSample> truth_of(const fs::path& dataset) {
  auto data = io::DatasetReader::open(dataset);
  EXPECT_TRUE(data) << data.error();
  std::vector<sensor::StateSample> truth;
  if (data) {
    for (const auto& t : data->truth()) truth.push_back(t);
  }
  return truth;
}

TEST(PovrayBars, AttitudeOnTheParabolicMirror) {
  const Replayed r = record_render_replay("attitude", "manual", "omni");
  ASSERT_FALSE(r.dataset.empty());
  const auto rows = score::read_attitude_csv((r.estimates / "attitude.csv").string());
  ASSERT_TRUE(rows) << rows.error();
  const auto truth = truth_of(r.dataset);
  ASSERT_FALSE(truth.empty());
  const score::AttitudeScore s = score::score_attitude(*rows, truth);
  std::printf(
      "attitude on POV-Ray, %d frames: roll RMSE %.3f deg, pitch %.3f deg, yaw %.3f deg; valid "
      "roll/pitch %.1f %%, yaw %.1f %%\n",
      s.rows, s.roll_deg.rmse, s.pitch_deg.rmse, s.yaw_deg.rmse,
      100.0 * s.valid_roll_pitch / s.rows, 100.0 * s.valid_yaw / s.rows);
  EXPECT_GE(s.rows, static_cast<int>(kFlightSeconds * 15) - 1);
  EXPECT_LE(s.roll_deg.rmse, 0.5);
  EXPECT_LE(s.pitch_deg.rmse, 0.5);
  EXPECT_LE(s.yaw_deg.rmse, 1.0);
  EXPECT_GE(s.valid_roll_pitch, 0.95 * s.rows);
  EXPECT_GE(s.valid_yaw, 0.95 * s.rows);
}

TEST(PovrayBars, StereoHeightAndMotion) {
  const Replayed r = record_render_replay("stereo", "stereo-survey", "stereo");
  ASSERT_FALSE(r.dataset.empty());
  const auto rows = score::read_stereo_csv((r.estimates / "stereo.csv").string());
  ASSERT_TRUE(rows) << rows.error();
  const auto truth = truth_of(r.dataset);
  ASSERT_FALSE(truth.empty());
  const score::StereoScore s = score::score_stereo(*rows, truth);
  const double height_pct = 100 * s.height_m.rmse / s.mean_height_m;
  const double drift_pct = 100 * s.end_drift_m / s.distance_flown_m;
  std::printf(
      "stereo on POV-Ray, %d pairs: height RMSE %.4f m = %.2f %% of %.2f m; end drift %.3f m = "
      "%.2f %% of %.2f m; yaw RMSE %.3f deg; valid height %.1f %%, motion %.1f %%\n",
      s.rows, s.height_m.rmse, height_pct, s.mean_height_m, s.end_drift_m, drift_pct,
      s.distance_flown_m, s.yaw_deg.rmse, 100.0 * s.valid_height / s.rows,
      100.0 * s.valid_motion / s.rows);
  EXPECT_GE(s.rows, static_cast<int>(kFlightSeconds * 15) - 1);
  EXPECT_GT(s.distance_flown_m, 5.0);  // the survey moves: drift is measured over metres
  EXPECT_LE(height_pct, 2.0);
  EXPECT_LE(drift_pct, 2.0);
  EXPECT_LE(s.yaw_deg.rmse, 1.0);
  EXPECT_GE(s.valid_height, 0.95 * s.rows);
  EXPECT_GE(s.valid_motion, 0.95 * s.rows);
}

}  // namespace
