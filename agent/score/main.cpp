// vireo-score: the agent's estimates (--estimates DIR) against a dataset's truth and onboard
// IMU/EKF state (the dataset the run recorded or replayed), as the issues' accuracy tables;
// `vireo-score tracking` scores tracking.csv against a benchmark's boxes; `vireo-score
// import-sequence` makes a benchmark's image sequence a dataset the agent replays.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "io/dataset.h"
#include "io/sequence_import.h"
#include "score/score.h"
#include "score/tracking_score.h"
#include "tools/guarded_main.h"

namespace {

using namespace vireo;

void print_stats(const char* name, const score::Stats& s, const char* unit) {
  std::printf("  %-8s n %5d  mean %+9.4f  RMSE %8.4f  MSE %9.5f  max %8.4f %s\n", name, s.n, s.mean,
              s.rmse, s.mse(), s.max_abs, unit);
}

}  // namespace

int score_tracking(const std::string& dataset, const std::string& estimates,
                   const std::string& boxes_file, const std::string& camera, double fail_below) {
  auto data = io::DatasetReader::open(dataset);
  if (!data) {
    std::fprintf(stderr, "vireo-score: %s\n", data.error().c_str());
    return 2;
  }
  const int cam = sensor::camera_index(data->cameras(), camera);
  if (cam < 0) {
    std::fprintf(stderr, "vireo-score: %s has no camera %s\n", dataset.c_str(), camera.c_str());
    return 2;
  }
  auto boxes = score::read_boxes(boxes_file);
  if (!boxes) {
    std::fprintf(stderr, "vireo-score: %s\n", boxes.error().c_str());
    return 2;
  }
  std::vector<std::int64_t> stamps;
  for (const auto& f : data->frames(cam)) stamps.push_back(f.stamp_ns);
  if (stamps.size() != boxes->size()) {
    std::fprintf(stderr, "vireo-score: %s has %zu boxes, %s/%s has %zu frames\n",
                 boxes_file.c_str(), boxes->size(), dataset.c_str(), camera.c_str(), stamps.size());
    return 2;
  }
  const std::string csv = (std::filesystem::path(estimates) / "tracking.csv").string();
  auto rows = score::read_tracking_csv(csv);
  if (!rows) {
    std::fprintf(stderr, "vireo-score: %s\n", rows.error().c_str());
    return 2;
  }
  const score::TrackingScore s = score::score_tracking(stamps, *boxes, *rows);
  std::printf(
      "tracking vs %s: %d frames, precision@20px %.1f %%, success AUC %.3f, frames lost %d "
      "(%d without a row), mean centre error %.1f px\n",
      boxes_file.c_str(), s.frames, 100 * s.precision_20, s.success_auc, s.lost, s.missing_rows,
      s.mean_centre_error_px);
  if (s.precision_20 < fail_below) {
    std::fprintf(stderr, "vireo-score: precision@20px %.1f %% is below --fail-below %.1f %%\n",
                 100 * s.precision_20, 100 * fail_below);
    return 1;
  }
  return 0;
}

static int run(int argc, char** argv) {
  CLI::App app("vireo-score: the agent's estimates against a dataset's truth and onboard state");
  app.set_version_flag("--version", std::string("vireo-score ") + VIREO_VERSION);
  app.require_subcommand(0, 1);
  std::string dataset, estimates;
  app.add_option("--dataset", dataset, "the dataset (ASL/EuRoC layout) the estimates came from");
  app.add_option("--estimates", estimates, "the agent's --estimates DIR");

  CLI::App* tracking = app.add_subcommand(
      "tracking", "tracking.csv against a benchmark's boxes: precision@20px, success AUC, lost");
  std::string t_dataset, t_estimates, boxes_file, camera = "cam_track";
  double fail_below = 0;
  tracking->add_option("--dataset", t_dataset, "the dataset the agent replayed")->required();
  tracking->add_option("--estimates", t_estimates, "the agent's --estimates DIR")->required();
  tracking->add_option("--boxes", boxes_file, "x,y,w,h per frame, 1-based (UAV123, OTB)")
      ->required();
  tracking->add_option("--camera", camera, "the tracking camera's folder")->capture_default_str();
  tracking->add_option("--fail-below", fail_below, "exit 1 when precision@20px is below this share")
      ->check(CLI::Range(0.0, 1.0));

  CLI::App* import = app.add_subcommand(
      "import-sequence", "a folder of numbered frames (UAV123, OTB) as a one-camera dataset");
  io::SequenceImport imp;
  std::string frames_dir, out_dir;
  import->add_option("--frames", frames_dir, "the frames (.jpg, .jpeg, .png, in name order)")
      ->required();
  import->add_option("--out", out_dir, "the dataset to write (must not hold mav0 yet)")->required();
  import->add_option("--rate", imp.rate_hz, "frame rate, Hz")->capture_default_str();
  import->add_option("--camera", imp.camera, "the camera's folder name")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (*tracking) return score_tracking(t_dataset, t_estimates, boxes_file, camera, fail_below);
  if (*import) {
    imp.frames_dir = frames_dir;
    imp.out_dir = out_dir;
    auto n = io::import_sequence(imp);
    if (!n) {
      std::fprintf(stderr, "vireo-score: %s\n", n.error().c_str());
      return 2;
    }
    std::printf("%s: %d frames of %s as %s at %.6g Hz\n", out_dir.c_str(), *n, frames_dir.c_str(),
                imp.camera.c_str(), imp.rate_hz);
    return 0;
  }
  if (dataset.empty() || estimates.empty()) {
    std::fprintf(stderr, "vireo-score: --dataset and --estimates are required (see --help)\n");
    return 2;
  }
  auto data = io::DatasetReader::open(dataset);
  if (!data) {
    std::fprintf(stderr, "vireo-score: %s\n", data.error().c_str());
    return 2;
  }
  struct Reference {
    const char* name;
    std::vector<sensor::StateSample> states;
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

int main(int argc, char** argv) {
  return vireo::tools::guarded_main("vireo-score", run, argc, argv);
}
