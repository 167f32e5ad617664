// vireo-stereo-survey: the stereo estimators on a simulated flight against truth.
//   vireo-stereo-survey [--scenario NAME] [--duration S] [--seed N] [--csv FILE] [--no-icp]
// Prints the figures of issue 5's bars; --csv writes one row per frame pair (for the charts).
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "io/sources.h"
#include "sim/source.h"
#include "stereo/survey.h"

int main(int argc, char** argv) {
  using namespace vireo;
  std::string scenario = "stereo-survey", csv;
  double duration_s = 60;
  std::uint64_t seed = 1;
  stereo::OdometryConfig config;
  bool dropouts = false;  // 3 black pairs every 2 s; prints kept / moved (survey_test.cpp)
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "vireo-stereo-survey: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--scenario") {
      scenario = value();
    } else if (a == "--duration") {
      duration_s = std::stod(value());
    } else if (a == "--seed") {
      seed = std::stoull(value());
    } else if (a == "--csv") {
      csv = value();
    } else if (a == "--quality") {
      config.height.corners.quality_level = std::stod(value());
    } else if (a == "--sparse-corners") {
      config = stereo::OdometryConfig::sparse_corners();
    } else if (a == "--dropouts") {
      dropouts = true;
    } else if (a == "--median-cap") {
      config.height.corners.median_cap = std::stod(value());
    } else if (a == "--reseed") {
      config.reseed_search = true;
    } else if (a == "--no-reseed") {
      config.reseed_search = false;
    } else if (a == "--max-corners") {
      config.height.corners.max_corners = std::stoi(value());
    } else if (a == "--cell") {
      config.height.corners.cell_px = std::stoi(value());
    } else if (a == "--patch-sigma") {
      config.height.corners.min_patch_sigma = std::stof(value());
    } else if (a == "--unique") {
      config.height.match.unique_margin = std::stof(value());
    } else if (a == "--temporal-zncc") {
      config.min_zncc = std::stof(value());
    } else if (a == "--search") {
      config.search_radius_px = std::stod(value());
    } else if (a == "--wide") {
      config.wide_search_radius_px = std::stod(value());
    } else if (a == "--min-inliers") {
      config.min_inliers = std::stoi(value());
    } else if (a == "--frame-to-frame") {
      config.keyframe_min_inliers = 1 << 30;  // every frame becomes the keyframe
    } else if (a == "--smooth-above") {
      config.height.noise.smooth_above_sigma = std::stod(value());
    } else if (a == "--smooth-kernel") {
      config.height.noise.smooth_kernel = std::stoi(value());
    } else if (a == "--max-residual") {
      config.height.noise.max_residual_sigma = std::stod(value());
    } else if (a == "--patch-noise") {
      config.height.noise.patch_sigma_per_noise = std::stod(value());
    } else if (a == "--noise-block") {
      config.height.noise.block_px = std::stoi(value());
    } else if (a == "--noise-quantile") {
      config.height.noise.quantile = std::stod(value());
    } else if (a == "--no-icp") {
      config.refine_icp = false;
    } else {
      std::cerr
          << "usage: vireo-stereo-survey [--scenario NAME] [--duration S] [--seed N] "
             "[--csv FILE] [--no-icp] [--frame-to-frame]\n"
             "  tuning: [--quality Q] [--max-corners N] [--cell PX] [--unique MARGIN] "
             "[--patch-sigma G]\n"
             "          [--sparse-corners (first)] [--dropouts] [--median-cap K] [--[no-]reseed]\n"
             "          [--temporal-zncc Z] [--search PX] [--wide PX] [--min-inliers N]\n"
             "          [--smooth-above SIGMA] [--smooth-kernel 3|5] [--patch-noise K] "
             "[--noise-block PX]\n"
             "          [--noise-quantile Q]"
             "          [--max-residual SIGMA]\n";
      return a == "--help" ? 0 : 2;
    }
  }
  const auto s = sim::load_scenario(scenario, VIREO_SCENARIO_DIR);
  if (!s.ok()) {
    std::cerr << "vireo-stereo-survey: " << s.error() << "\n";
    return 1;
  }
  if (dropouts) {
    const auto blank = [](int pair) { return pair > 15 && pair % 30 < 3; };
    const auto kept = stereo::test::run_survey(*s, duration_s, seed, config, blank);
    auto at_once = config;
    at_once.max_lost_frames_on_key = 0;
    const auto moved = stereo::test::run_survey(*s, duration_s, seed, at_once, blank);
    std::cout << "kept: " << stereo::test::summary(kept)
              << "\nmoved: " << stereo::test::summary(moved) << "\nratio "
              << kept.end_drift_m / moved.end_drift_m << "\n";
    return 0;
  }
  const auto r = stereo::test::run_survey(*s, duration_s, seed, config);
  if (!csv.empty()) {
    std::ofstream out(csv);
    out << "timestamp_ns,valid,height_m,true_height_m,body_height_m,true_body_height_m,x_m,y_m,"
           "yaw_rad,true_x_m,true_y_m,true_yaw_rad,matched,inliers,motion_inliers,keyframe,"
           "residual_px,noise_sigma,smoothing_kernel,patch_sigma,motion_matches,reason\n";
    for (const auto& w : r.rows)
      out << w.stamp_ns << "," << w.valid << "," << w.height_m << "," << w.true_height_m << ","
          << w.body_height_m << "," << w.true_body_height_m << "," << w.x_m << "," << w.y_m << ","
          << w.yaw_rad << "," << w.true_x_m << "," << w.true_y_m << "," << w.true_yaw_rad << ","
          << w.matched << "," << w.inliers << "," << w.motion_inliers << "," << w.keyframe << ","
          << w.residual_px << "," << w.noise_sigma << "," << w.smoothed << "," << w.patch_sigma
          << "," << w.motion_matches << ",\"" << w.reason << "\"\n";
  }
  std::cout << stereo::test::summary(r) << "\n";
  return 0;
}
