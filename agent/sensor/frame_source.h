/// @file
/// Where the vision loops get their frames and the vehicle's state (design.md §2 rule 5): the
/// simulator, a dataset replay and a V4L2 device or video file all implement FrameSource, so the
/// loops cannot tell them apart. The interface sits below all of them, so a vision core or the
/// agent's runtime never depends on a particular source (the simulator least of all).
///
/// Thread-safety: a FrameSource is driven by one thread (`next()`); `actuators()` methods may be
/// called from any thread.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "sensor/camera_info.h"
#include "sensor/samples.h"

namespace vireo::sensor {

struct Frame {
  std::string camera;    ///< CameraInfo::name
  int camera_index = 0;  ///< into FrameSource::cameras()
  std::int64_t stamp_ns = 0;
  std::uint64_t sequence = 0;  ///< frame number of this camera in the source
  cv::Mat image;               ///< CV_8UC3 BGR (or CV_8UC1 for grey sources)
};

/// One item of a source's stream, in timestamp order.
using Event = std::variant<Frame, TruthSample, OnboardSample, GpsSample, PanTiltSample>;

std::int64_t stamp_ns(const Event& e);

/// What a controllable source (the simulator) accepts: the tracking controllers' outputs.
/// Thread-safe; a command takes effect before the next event the source produces.
class Actuators {
 public:
  virtual ~Actuators() = default;
  /// Servo commands on the 0..255 scale (clamped).
  virtual void command_pantilt(double pan_cmd, double tilt_cmd) = 0;
  /// Hold a heading (yaw, rad) instead of the pilot's.
  virtual void command_heading(double yaw_rad) = 0;
  virtual void release_heading() = 0;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The cameras, fixed for the source's life.
  virtual const std::vector<CameraInfo>& cameras() const = 0;
  /// The next event, or nullopt at the end (then `error()` says whether it ended badly).
  /// May block (a live camera).
  virtual std::optional<Event> next() = 0;
  /// Empty while all is well; the reason once the source failed.
  virtual std::string error() const { return {}; }
  /// The simulator's actuators; nullptr for sources that cannot be commanded.
  virtual Actuators* actuators() { return nullptr; }
  /// First and last stamps when known in advance (datasets, a simulation with a duration): for
  /// progress reports.
  virtual std::optional<std::pair<std::int64_t, std::int64_t>> span_ns() const {
    return std::nullopt;
  }
  /// True for sources that run on the wall clock themselves (a live camera).
  virtual bool live() const { return false; }
  /// One line for logs: "sim:manual (seed 1)", "dataset:/data/run1", "v4l2:/dev/video0".
  virtual std::string description() const = 0;
};

}  // namespace vireo::sensor
