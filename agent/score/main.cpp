// vireo-score: the agent's estimates (--estimates DIR) against a dataset's truth and onboard
// IMU/EKF state (the dataset the run recorded or replayed), as the issues' accuracy tables.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

#include "io/dataset.h"
#include "score/score.h"

namespace {

using namespace vireo;

void print_stats(const char* name, const score::Stats& s, const char* unit) {
  std::printf("  %-8s n %5d  mean %+9.4f  RMSE %8.4f  MSE %9.5f  max %8.4f %s\n", name, s.n, s.mean,
              s.rmse, s.mse(), s.max_abs, unit);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("vireo-score: the agent's estimates against a dataset's truth and onboard state");
  app.set_version_flag("--version", std::string("vireo-score ") + VIREO_VERSION);
  std::string dataset, estimates;
  app.add_option("--dataset", dataset, "the dataset (ASL/EuRoC layout) the estimates came from")
      ->required();
  app.add_option("--estimates", estimates, "the agent's --estimates DIR")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  auto data = io::DatasetReader::open(dataset);
  if (!data) {
    std::fprintf(stderr, "vireo-score: %s\n", data.error().c_str());
    return 2;
  }
  struct Reference {
    const char* name;
    std::vector<sim::StateSample> states;
  } refs[2] = {{"truth", {}}, {"onboard", {}}};
  for (const auto& t : data->truth()) refs[0].states.push_back(t);
  for (const auto& o : data->onboard()) refs[1].states.push_back(o);

  const std::filesystem::path dir(estimates);
  int scored = 0;
  if (std::filesystem::exists(dir / "attitude.csv")) {
    auto rows = score::read_attitude_csv((dir / "attitude.csv").string());
    if (!rows) {
      std::fprintf(stderr, "vireo-score: %s\n", rows.error().c_str());
      return 2;
    }
    for (const Reference& r : refs) {
      if (r.states.empty()) continue;
      const score::AttitudeScore s = score::score_attitude(*rows, r.states);
      std::printf("attitude vs %s: %d frames, roll/pitch valid %.1f %%, yaw valid %.1f %%\n",
                  r.name, s.rows, s.rows ? 100.0 * s.valid_roll_pitch / s.rows : 0.0,
                  s.rows ? 100.0 * s.valid_yaw / s.rows : 0.0);
      print_stats("roll", s.roll_deg, "deg");
      print_stats("pitch", s.pitch_deg, "deg");
      print_stats("yaw", s.yaw_deg, "deg (relative to the first frame)");
      ++scored;
    }
  }
  if (std::filesystem::exists(dir / "stereo.csv")) {
    auto rows = score::read_stereo_csv((dir / "stereo.csv").string());
    if (!rows) {
      std::fprintf(stderr, "vireo-score: %s\n", rows.error().c_str());
      return 2;
    }
    for (const Reference& r : refs) {
      if (r.states.empty()) continue;
      const score::StereoScore s = score::score_stereo(*rows, r.states);
      std::printf("stereo vs %s: %d frame pairs, height valid %.1f %%, motion valid %.1f %%\n",
                  r.name, s.rows, s.rows ? 100.0 * s.valid_height / s.rows : 0.0,
                  s.rows ? 100.0 * s.valid_motion / s.rows : 0.0);
      print_stats("height", s.height_m, "m");
      std::printf("  height RMSE %.2f %% of the mean height %.2f m\n",
                  s.mean_height_m > 0 ? 100 * s.height_m.rmse / s.mean_height_m : 0.0,
                  s.mean_height_m);
      print_stats("x", s.x_m, "m");
      print_stats("y", s.y_m, "m");
      print_stats("yaw", s.yaw_deg, "deg");
      std::printf("  end-point drift %.3f m over %.2f m flown (%.2f %%)\n", s.end_drift_m,
                  s.distance_flown_m,
                  s.distance_flown_m > 0 ? 100 * s.end_drift_m / s.distance_flown_m : 0.0);
      ++scored;
    }
  }
  if (scored == 0) {
    std::fprintf(stderr,
                 "vireo-score: nothing to score: %s has no attitude.csv or stereo.csv, or "
                 "the dataset has no truth or onboard state\n",
                 estimates.c_str());
    return 2;
  }
  return 0;
}
