/// @file
/// The attitude loop (paper §3): every omni frame gives roll and pitch from the skyline and yaw
/// from the visual compass (levelled with that roll and pitch). Publishes an AttitudeEstimate per
/// frame (with the skyline ellipse and points for the ground station's overlay) and writes
/// attitude.csv (design.md §3.1) with --estimates. A frame that gives no trustworthy estimate
/// has valid = 0, NaN values and the reason.
///
/// Threads: on_frame() on the source thread hands the frame to the loop's worker (latest wins in
/// real time, every frame in order at --speed max).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "attitude/compass.h"
#include "attitude/skyline.h"
#include "protocol/schema.h"
#include "runtime/csv_file.h"
#include "runtime/loop_worker.h"
#include "sensor/frame_source.h"

namespace vireo::runtime {

struct VisionLoopConfig {
  bool lockstep = false;
  std::optional<std::filesystem::path> estimates_dir;
};

class AttitudeLoop {
 public:
  using Publish = std::function<void(const protocol::AttitudeEstimate&)>;

  /// Fails when the camera is not an omni camera or attitude.csv cannot be created.
  static base::Result<std::unique_ptr<AttitudeLoop>, std::string> create(
      const sensor::CameraInfo& camera, VisionLoopConfig config, Publish publish);
  ~AttitudeLoop();

  const std::string& camera() const { return camera_; }
  void on_frame(const sensor::Frame& frame);
  protocol::LoopStat stat(std::int64_t now_ns) const { return worker_->stat(now_ns); }
  std::string error() const { return csv_ ? csv_->error() : std::string(); }
  /// "" or the frames the loop failed on (LoopWorker::failure).
  std::string failure() const { return worker_->failure(); }

 private:
  AttitudeLoop(const sensor::CameraInfo& camera, VisionLoopConfig config, Publish publish);
  void process(const sensor::Frame& frame);

  std::string camera_;
  attitude::SkylineAttitude skyline_;
  attitude::VisualCompass compass_;
  Publish publish_;
  std::unique_ptr<CsvFile> csv_;
  std::unique_ptr<LoopWorker> worker_;  ///< last: joined first
};

}  // namespace vireo::runtime
