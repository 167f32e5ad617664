/// @file
/// The stereo loop (paper §4): every left/right frame pair (same stamp) gives the height above
/// the ground plane and the motion since the first frame (x, y, yaw). Publishes a StereoEstimate
/// per pair and writes stereo.csv (design.md §3.1) with --estimates.
///
/// Threads: on_frame() on the source thread pairs the frames and hands each pair to the loop's
/// worker (latest wins in real time, every pair in order at --speed max).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "protocol/schema.h"
#include "runtime/attitude_loop.h"
#include "runtime/csv_file.h"
#include "runtime/loop_worker.h"
#include "sensor/frame_source.h"
#include "stereo/odometry.h"

namespace vireo::runtime {

class StereoLoop {
 public:
  using Publish = std::function<void(const protocol::StereoEstimate&)>;

  /// Fails with the calibration's reason (zero baseline, sizes) or when stereo.csv cannot be
  /// created.
  static base::Result<std::unique_ptr<StereoLoop>, std::string> create(
      const sensor::CameraInfo& left, const sensor::CameraInfo& right, VisionLoopConfig config,
      Publish publish);
  ~StereoLoop();

  void on_frame(const sensor::Frame& frame);
  protocol::LoopStat stat(std::int64_t now_ns) const { return worker_->stat(now_ns); }
  std::string error() const { return csv_ ? csv_->error() : std::string(); }
  /// "" or the frames the loop failed on (LoopWorker::failure).
  std::string failure() const { return worker_->failure(); }

 private:
  StereoLoop(stereo::StereoRig rig, std::string left, std::string right, VisionLoopConfig config,
             Publish publish);
  void process(const sensor::Frame& left, const sensor::Frame& right);

  std::string left_name_, right_name_;
  stereo::StereoOdometry odometry_;
  Publish publish_;
  std::unique_ptr<CsvFile> csv_;
  std::optional<sensor::Frame> pending_left_, pending_right_;  ///< source thread only
  std::unique_ptr<LoopWorker> worker_;                         ///< last: joined first
};

}  // namespace vireo::runtime
