/// @file
/// Scoring the tracker against a benchmark's boxes (UAV123, OTB: one `x,y,w,h` line per frame),
/// with the scores those benchmarks use (Wu et al., "Online Object Tracking: A Benchmark", CVPR
/// 2013; Mueller et al., ECCV 2016):
/// - precision at 20 px: the share of frames whose tracked centre is within 20 px of the box's;
/// - success AUC: the mean, over overlap thresholds 0, 0.05, ..., 1, of the share of frames
///   whose box overlap (IoU) exceeds the threshold;
/// - frames lost: frames with no tracked target (no row, or valid = 0). Both scores count them
///   as misses. Frames whose box is absent (NaN) are not scored.
///
/// Pixel convention: Vireo's (pixel (0, 0) is the top-left pixel's centre; a box (x, y, w, h)
/// spans pixels x .. x + w - 1). Benchmark files are 1-based: read_boxes shifts them by 1.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/result.h"

namespace vireo::score {

struct BenchmarkBox {
  double x_px = 0, y_px = 0, width_px = 0, height_px = 0;  ///< 0-based, Vireo's convention
  bool present = true;                                     ///< false: NaN in the file
};

/// Reads `x,y,w,h` lines (commas, spaces or tabs; 1-based as UAV123/OTB write them).
base::Result<std::vector<BenchmarkBox>, std::string> read_boxes(const std::string& path);

struct TrackedRow {
  std::int64_t stamp_ns = 0;
  bool valid = false;
  double u_px = 0, v_px = 0;          ///< the tracked centre
  double box_w_px = 0, box_h_px = 0;  ///< NaN when tracking.csv has no box columns
};

/// Reads tracking.csv as the agent writes it (design.md §3.1, box_w_px/box_h_px optional).
base::Result<std::vector<TrackedRow>, std::string> read_tracking_csv(const std::string& path);

struct TrackingScore {
  int frames = 0;                   ///< frames with a box present
  int lost = 0;                     ///< of those, with no tracked target
  int missing_rows = 0;             ///< of those lost, with no row at all
  double precision_20 = 0;          ///< share, 0..1
  double success_auc = 0;           ///< 0..1; NaN without box sizes
  double mean_centre_error_px = 0;  ///< over the tracked frames
};

/// Frame k of the sequence (stamp frame_stamps_ns[k]) against boxes[k]; rows are matched by
/// stamp. Precondition: frame_stamps_ns.size() == boxes.size().
TrackingScore score_tracking(const std::vector<std::int64_t>& frame_stamps_ns,
                             const std::vector<BenchmarkBox>& boxes,
                             const std::vector<TrackedRow>& rows, double precision_px = 20);

}  // namespace vireo::score
