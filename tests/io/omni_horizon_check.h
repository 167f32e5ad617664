// An independent geometric check of a dataset's omni images: the true horizon, placed with
// cv::omnidir::projectPoints (OpenCV contrib) from the recorded truth and the camera's sensor.yaml,
// against the skyline rendered in the images, measured along radial lines around the ring.
//
// Independent of Vireo's own code on purpose: sensor.yaml is read with yaml-cpp, the CSV files by
// hand, the projection is OpenCV's; only the dataset layout is shared.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace vireo::io::check {

struct HorizonOptions {
  double azimuth_step_deg = 2.0;  ///< one radial line every this many degrees around the ring
  double search_px = 10.0;        ///< look for the skyline within +-this of the true horizon
  std::string camera = "cam_omni";
  int max_frames = 0;  ///< 0 = every frame
};

struct FrameResult {
  long long stamp_ns = 0;
  int lines = 0;         ///< radial lines measured (unmasked, edge found)
  double median_px = 0;  ///< median skyline offset (outward positive)
  double spread_px = 0;  ///< P95 - P5 of the offsets: the bar's "spread around the ring"
  double range_px = 0;   ///< max - min (every line, outliers included)
};

struct HorizonReport {
  std::string error;  ///< non-empty: the check could not run
  std::vector<FrameResult> frames;
  double max_spread_px = 0;
  double median_spread_px = 0;
  double p95_spread_px = 0;
  double max_range_px = 0;
  double median_offset_px = 0;
};

HorizonReport check_omni_horizon(const std::filesystem::path& dataset,
                                 const HorizonOptions& o = {});

}  // namespace vireo::io::check
