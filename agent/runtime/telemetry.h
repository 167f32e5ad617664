/// @file
/// What the agent streams besides health: the vehicle state (onboard IMU/EKF, truth when the
/// source has it, the pan-tilt platform) and JPEG thumbnails of one camera, chosen from the
/// ground station (camera, width, quality, rate; default the omni camera at 10 fps).
///
/// Thread-safety: open() and observe() run on the source thread; thumbnails are encoded there
/// and handed to `on_thumbnail` (which must post to the I/O thread); every other member may be
/// called from any thread.
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "protocol/schema.h"
#include "sensor/frame_source.h"

namespace vireo::runtime {

/// The state fields of a source sample (Euler ZYX from the quaternion).
protocol::StateEstimate to_estimate(const sensor::StateSample& s);

/// A thumbnail of `frame`: resized to at most `max_width` (keeping the aspect, INTER_AREA),
/// JPEG at `quality`. Grey frames stay grey.
protocol::ThumbnailInfo make_thumbnail(const sensor::Frame& frame, int max_width, int quality,
                                       std::vector<std::uint8_t>& jpeg);

/// Why `s` cannot be streamed from `cameras`, or "" ("set_thumbnails: camera 'cam_x' unknown
/// (cam_omni, cam_left)").
std::string check_thumbnails(const protocol::SetThumbnails& s,
                             const std::vector<protocol::CameraDesc>& cameras);

class Telemetry {
 public:
  /// The encoded transfer (protocol/thumbnail.h) of one thumbnail.
  std::function<void(std::vector<std::uint8_t>)> on_thumbnail;

  void open(const sensor::FrameSource& source);
  void observe(const sensor::Event& event);

  /// The newest state; nullopt before the source gave any.
  std::optional<protocol::VehicleState> vehicle_state() const;
  std::string source() const;
  std::vector<protocol::CameraDesc> cameras() const;
  protocol::SetThumbnails thumbnails() const;
  /// Applies new settings, or returns why not (check_thumbnails); "" when applied.
  std::string set_thumbnails(const protocol::SetThumbnails& s);

 private:
  mutable std::mutex mutex_;
  std::string source_;
  std::vector<protocol::CameraDesc> cameras_;
  protocol::SetThumbnails settings_;
  bool have_state_ = false;
  protocol::VehicleState state_;
  std::int64_t next_thumbnail_ns_ = 0;  ///< steady clock
  std::vector<std::uint8_t> jpeg_;      ///< source thread only
};

}  // namespace vireo::runtime
