/// @file
/// The FrameSource implementations: the simulator, a dataset replay, a V4L2 device or video file;
/// a wrapper that paces any source to the wall clock (`--speed realtime`); and the way the
/// command line names them (`sim`, `dataset:DIR`, `v4l2:/dev/videoN`, `video:FILE`).
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "base/result.h"
#include "io/dataset.h"
#include "sensor/frame_source.h"

namespace vireo::io {

class DatasetSource : public sensor::FrameSource {
 public:
  explicit DatasetSource(DatasetReader reader) : reader_(std::move(reader)) {}
  static base::Result<std::unique_ptr<DatasetSource>, std::string> open(const fs::path& dir);

  const std::vector<sensor::CameraInfo>& cameras() const override { return reader_.cameras(); }
  std::optional<sensor::Event> next() override { return reader_.next(); }
  std::string error() const override { return reader_.error(); }
  std::optional<std::pair<std::int64_t, std::int64_t>> span_ns() const override {
    return reader_.span_ns();
  }
  std::string description() const override { return "dataset:" + reader_.dir().string(); }
  DatasetReader& reader() { return reader_; }

 private:
  DatasetReader reader_;
};

/// A V4L2 device or a video file through cv::VideoCapture, as one camera. Without a calibration
/// file the camera is a pinhole with a 60 deg horizontal field of view guessed from the size.
/// Stamps: a file's own position (CAP_PROP_POS_MSEC); a device's steady-clock time since open.
class VideoSource : public sensor::FrameSource {
 public:
  /// `target`: "/dev/videoN" or a file path; `camera_name` names the stream (default cam_track);
  /// `calibration`: an optional sensor.yaml for it.
  static base::Result<std::unique_ptr<VideoSource>, std::string> open(
      const std::string& target, bool device, const std::string& camera_name = "cam_track",
      const std::optional<fs::path>& calibration = std::nullopt);
  ~VideoSource() override;

  const std::vector<sensor::CameraInfo>& cameras() const override { return cameras_; }
  std::optional<sensor::Event> next() override;
  std::string error() const override { return error_; }
  bool live() const override { return device_; }
  std::string description() const override;

 private:
  VideoSource() = default;
  struct Capture;
  std::unique_ptr<Capture> cap_;
  std::string target_;
  bool device_ = false;
  std::vector<sensor::CameraInfo> cameras_;
  std::uint64_t sequence_ = 0;
  std::int64_t last_stamp_ = -1;
  std::chrono::steady_clock::time_point start_;
  std::string error_;
};

/// Hands out another source's events no faster than their stamps on the wall clock
/// (`--speed realtime`); `speed` > 1 replays faster. Live sources pass through.
class PacedSource : public sensor::FrameSource {
 public:
  PacedSource(std::unique_ptr<sensor::FrameSource> inner, double speed = 1.0);
  const std::vector<sensor::CameraInfo>& cameras() const override { return inner_->cameras(); }
  std::optional<sensor::Event> next() override;
  std::string error() const override { return inner_->error(); }
  sensor::Actuators* actuators() override { return inner_->actuators(); }
  std::optional<std::pair<std::int64_t, std::int64_t>> span_ns() const override {
    return inner_->span_ns();
  }
  bool live() const override { return true; }
  std::string description() const override { return inner_->description(); }

 private:
  std::unique_ptr<sensor::FrameSource> inner_;
  double speed_;
  std::optional<std::int64_t> first_stamp_;
  std::chrono::steady_clock::time_point start_;
};

/// A source spec from the command line.
struct SourceSpec {
  enum class Kind { sim, dataset, v4l2, video } kind = Kind::sim;
  std::string target;  ///< DIR, device or file
};
/// "sim", "dataset:DIR", "v4l2:/dev/videoN", "video:FILE"; an error names what is accepted.
base::Result<SourceSpec, std::string> parse_source_spec(const std::string& text);

}  // namespace vireo::io
