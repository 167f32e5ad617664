/// @file
/// What the agent streams besides health: the vehicle state (onboard IMU/EKF, truth when the
/// source has it, the pan-tilt platform) and JPEG thumbnails of one camera, chosen from the
/// ground station (camera, width, quality, rate; default the omni camera at 10 fps). With
/// --log-thumbnails, a second series of the same camera at the log's own rate and size for the
/// flight log, by the same encoder.
///
/// Thread-safety: open() and observe() run on the source thread; thumbnails are encoded there
/// (a frame that is not due is skipped, never queued) and handed to `on_thumbnail` (which must
/// post to the I/O thread) and `on_log_thumbnail`; every other member may be called from any
/// thread.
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
  /// The log's own thumbnails (set_log_thumbnails), in the same encoding; source thread.
  std::function<void(std::vector<std::uint8_t>)> on_log_thumbnail;

  void open(const sensor::FrameSource& source);
  void observe(const sensor::Event& event);

  /// The newest state; nullopt before the source gave any.
  std::optional<protocol::VehicleState> vehicle_state() const;
  std::string source() const;
  std::vector<protocol::CameraDesc> cameras() const;
  protocol::SetThumbnails thumbnails() const;
  /// Applies new settings, or returns why not (check_thumbnails); "" when applied.
  std::string set_thumbnails(const protocol::SetThumbnails& s);
  /// The log's series: rate, width and quality of `s` (checked by the caller); its camera is
  /// always the streamed one. Before open().
  void set_log_thumbnails(const protocol::SetThumbnails& s);

 private:
  /// Whether a thumbnail of the series is due now (steady clock); moves its next time.
  static bool due(float rate_hz, std::int64_t now, std::int64_t& next_ns);

  mutable std::mutex mutex_;
  std::string source_;
  std::vector<protocol::CameraDesc> cameras_;
  protocol::SetThumbnails settings_;
  bool have_state_ = false;
  protocol::VehicleState state_;
  std::int64_t next_thumbnail_ns_ = 0;  ///< steady clock
  std::optional<protocol::SetThumbnails> log_settings_;
  std::int64_t next_log_thumbnail_ns_ = 0;  ///< steady clock
  std::vector<std::uint8_t> jpeg_;          ///< source thread only
};

}  // namespace vireo::runtime
