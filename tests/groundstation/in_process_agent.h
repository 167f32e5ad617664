/// @file
/// An agent-side Link on its own io thread, for GUI tests: answers heartbeats like vireo-agent,
/// sends AgentHealth at 10 Hz (with cameras and thumbnail settings), VehicleState at 20 Hz
/// (state_at(n): known values, so charts can be checked against them) and JPEG thumbnails at the
/// configured rate, and applies set_thumbnails like the real agent (unknown camera: rejected with
/// the same words). Stopping it and starting another on the same port looks like an agent restart
/// (a new session) to the ground station.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "protocol/auth.h"
#include "protocol/schema.h"

namespace vireo::gstest {

struct InProcessAgentOptions {
  std::vector<protocol::CameraDesc> cameras = {{"cam_omni", 640, 480, 20.f},
                                               {"cam_left", 320, 240, 10.f}};
  /// What it streams from the start; rate_hz 0 = no thumbnails.
  protocol::SetThumbnails thumbnails;
  bool vehicle_state = true;
  std::uint32_t encode_us = 2000;  ///< put into every ThumbnailInfo
};

class InProcessAgent {
 public:
  static constexpr int kStatePeriodMs = 50;

  /// Binds 127.0.0.1:`port` (0 = any free port) and starts. Throws if the port cannot be bound.
  InProcessAgent(const protocol::Key& key, std::uint16_t port, InProcessAgentOptions options = {});
  /// Stops the link, closes the socket and joins the io thread.
  ~InProcessAgent();
  InProcessAgent(const InProcessAgent&) = delete;
  InProcessAgent& operator=(const InProcessAgent&) = delete;

  std::uint16_t port() const { return port_; }
  std::uint32_t session_id() const { return session_id_; }

  /// The n-th VehicleState it sends (n = 0, 1, ...): stamp n * 50 ms; onboard roll 0.1 rad,
  /// pitch -0.05 rad, yaw from 170 deg turning +40 deg/s (wrapped to -180..180, so it crosses
  /// +180 after 0.25 s), down -12.5 m + 0.1 m/s * t (altitude falling); truth valid with roll
  /// 0.12 rad, pitch -0.04 rad, the same yaw + 1 deg (wrapped), down -12.0 m.
  static protocol::VehicleState state_at(std::uint64_t n);

  enum class Corruption {
    bad_header,  ///< jpeg_bytes does not match what follows
    bad_jpeg,    ///< a valid header, then bytes that are not a JPEG
  };
  /// Broadcasts one thumbnail_jpeg transfer that does not decode.
  void sendCorruptThumbnail(Corruption kind);
  /// Changes the streamed settings as if commanded (rate_hz 0 stops the thumbnails).
  void setThumbnails(const protocol::SetThumbnails& settings);

  /// Bodies of every set_thumbnails command received, applied or not, in order.
  std::vector<protocol::SetThumbnails> thumbnailCommands() const;
  std::uint64_t thumbnailsSent() const;
  std::uint64_t statesSent() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
  std::uint16_t port_ = 0;
  std::uint32_t session_id_ = 0;
};

}  // namespace vireo::gstest
