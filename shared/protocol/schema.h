/// @file
/// The Vireo link schema, defined once: every message, every field and its unit.
/// The codec, the property tests and `vireo-link schema` (which docs/protocol.md quotes) all walk
/// the `visit` functions below, so a field added here is encoded, decoded, tested and documented.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace vireo::protocol {

inline constexpr std::uint8_t kProtocolVersion = 2;
/// Largest datagram either side sends or accepts (no IP fragmentation on a 1500-byte MTU).
inline constexpr std::size_t kMaxDatagramBytes = 1400;
/// Largest slice of a chunked transfer carried by one Chunk message.
inline constexpr std::size_t kMaxChunkDataBytes = 1280;

enum class MessageType : std::uint8_t {
  heartbeat = 1,
  agent_health = 2,
  command = 3,
  command_ack = 4,
  chunk = 5,
  vehicle_state = 6,
  tracking_state = 7,
  attitude_estimate = 8,
  stereo_estimate = 9,
  recording_status = 10,
  probation_status = 11,
};

/// Who sent a datagram. Replay state is kept per (role, vehicle id).
enum class Role : std::uint8_t { agent = 1, ground_station = 2, probe = 3 };

enum class CommandKind : std::uint8_t {
  set_health_rate = 1,   ///< body: SetHealthRate
  reset_link_stats = 2,  ///< body: empty
  set_thumbnails = 3,    ///< body: SetThumbnails
  set_controller = 4,  ///< body: SetController (the definition came as a controller_json transfer)
  rollback_controller = 5,  ///< body: RollbackController
  select_template = 6,      ///< body: SelectTemplate
  release_template = 7,     ///< body: empty
  set_heading_control = 8,  ///< body: SetHeadingControl
  get_controller = 9,       ///< body: GetController; the file comes back as a controller_file
};

enum class AckResult : std::uint8_t { applied = 1, rejected = 2 };

/// What a chunked transfer carries: thumbnail_jpeg = ThumbnailInfo then the JPEG (thumbnail.h);
/// controller_json = a controller definition file (docs/fuzzy.md), UTF-8, ground station to
/// agent; controller_file = ControllerFileInfo then the file (controller_file.h), agent to ground
/// station, the answer to get_controller.
enum class ContentKind : std::uint8_t {
  blob = 1,
  thumbnail_jpeg = 2,
  controller_json = 3,
  controller_file = 4,
};

// Field descriptors: `v(name, member, unit, description)`; `bound` caps strings (bytes) and lists
// (entries) so a decoder never allocates more than the schema allows.
template <class T>
struct Bounded {
  T& value;
  std::size_t bound;
};
template <class T>
Bounded<T> bounded(T& value, std::size_t bound) {
  return {value, bound};
}

/// Sent by both sides at 2 Hz. Echoes give the round-trip time without synchronised clocks, and
/// `peer_session_id` proves the sender has heard this run of the receiver (a capture made before
/// the receiver started cannot contain it).
struct Heartbeat {
  static constexpr MessageType kType = MessageType::heartbeat;
  std::uint32_t peer_session_id = 0;
  std::int64_t echo_send_time_ns = 0;
  std::int64_t echo_hold_ns = 0;
  std::uint32_t heartbeats_heard = 0;

  template <class V>
  void visit(V& v) {
    v("peer_session_id", peer_session_id, "",
      "session id of the receiver as last heard by the sender; 0 = not heard yet");
    v("echo_send_time_ns", echo_send_time_ns, "ns",
      "send time (receiver's clock) of the last heartbeat heard from the receiver; 0 = none");
    v("echo_hold_ns", echo_hold_ns, "ns",
      "time between hearing that heartbeat and sending this one");
    v("heartbeats_heard", heartbeats_heard, "", "heartbeats heard from the receiver this session");
  }
  bool operator==(const Heartbeat&) const = default;
};

/// One loop of the agent: its measured rate and how often it missed its period.
struct LoopStat {
  std::string name;
  float rate_hz = 0;
  float period_max_ms = 0;
  std::uint32_t overruns = 0;

  template <class V>
  void visit(V& v) {
    v("name", bounded(name, 24), "", "loop name");
    v("rate_hz", rate_hz, "Hz", "iterations per second over the last second");
    v("period_max_ms", period_max_ms, "ms", "longest time between iterations over the last second");
    v("overruns", overruns, "", "iterations since start that took longer than the loop period");
  }
  bool operator==(const LoopStat&) const = default;
};

/// One drop reason and how many datagrams it rejected.
struct ReasonCount {
  std::uint8_t reason = 0;  ///< a DropReason value
  std::uint32_t count = 0;

  template <class V>
  void visit(V& v) {
    v("reason", reason, "", "DropReason code (docs/protocol.md)");
    v("count", count, "", "datagrams dropped for that reason");
  }
  bool operator==(const ReasonCount&) const = default;
};

/// The receive side of one link as one end sees it.
struct LinkCounters {
  std::uint64_t received = 0;
  std::uint64_t lost = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t reordered = 0;
  std::uint64_t rejected = 0;
  float loss_pct = 0;
  float rtt_ms = -1;
  float since_heard_ms = -1;
  std::vector<ReasonCount> rejected_by_reason;

  template <class V>
  void visit(V& v) {
    v("received", received, "", "authenticated datagrams accepted");
    v("lost", lost, "", "sequence numbers never received");
    v("duplicated", duplicated, "", "datagrams received twice (dropped)");
    v("reordered", reordered, "", "datagrams that arrived after a later one (accepted)");
    v("rejected", rejected, "", "datagrams dropped for any reason other than duplication");
    v("loss_pct", loss_pct, "%", "lost / (received + lost) over the last 10 s");
    v("rtt_ms", rtt_ms, "ms", "round-trip time from heartbeat echoes, smoothed; -1 = unknown");
    v("since_heard_ms", since_heard_ms, "ms", "time since the last accepted datagram; -1 = never");
    v("rejected_by_reason", bounded(rejected_by_reason, 16), "", "rejections split by reason");
  }
  bool operator==(const LinkCounters&) const = default;
};

/// One camera of the agent's source.
struct CameraDesc {
  std::string name;
  std::uint16_t width = 0;
  std::uint16_t height = 0;
  float rate_hz = 0;

  template <class V>
  void visit(V& v) {
    v("name", bounded(name, 24), "", "dataset folder name: cam_omni, cam_left, cam_track, ...");
    v("width", width, "px", "full-resolution width");
    v("height", height, "px", "full-resolution height");
    v("rate_hz", rate_hz, "Hz", "nominal frame rate; 0 = unknown");
  }
  bool operator==(const CameraDesc&) const = default;
};

/// What the agent streams as thumbnails (also the body of CommandKind::set_thumbnails).
struct SetThumbnails {
  std::string camera = "cam_omni";
  std::uint16_t max_width = 320;
  std::uint8_t quality = 70;
  float rate_hz = 10;

  template <class V>
  void visit(V& v) {
    v("camera", bounded(camera, 24), "", "camera to stream (a CameraDesc name)");
    v("max_width", max_width, "px", "thumbnail width, 16..4096; never above the camera's width");
    v("quality", quality, "", "JPEG quality, 1..100");
    v("rate_hz", rate_hz, "Hz", "thumbnails per second (wall clock), 0..30; 0 = off");
  }
  bool operator==(const SetThumbnails&) const = default;
};

/// The controller one slot of the agent runs.
struct ControllerStatus {
  std::string slot;
  std::uint64_t version = 0;
  std::vector<std::uint8_t> sha256;
  std::uint8_t history = 0;

  template <class V>
  void visit(V& v) {
    v("slot", bounded(slot, 16), "", "pan, tilt or heading");
    v("version", version, "", "definition version running");
    v("sha256", bounded(sha256, 32), "", "SHA-256 of the file it was loaded from");
    v("history", history, "", "versions held for rollback");
  }
  bool operator==(const ControllerStatus&) const = default;
};

/// The agent's flight log (its black box, docs/log-format.md), sent with every AgentHealth (which
/// has no room left in its datagram).
struct RecordingStatus {
  static constexpr MessageType kType = MessageType::recording_status;
  std::uint8_t state = 0;
  std::string file;
  std::uint64_t messages = 0;
  std::uint64_t dropped = 0;
  std::uint64_t bytes = 0;
  std::string error;

  template <class V>
  void visit(V& v) {
    v("state", state, "", "0 off (--no-log), 1 recording, 2 stopped on an error");
    v("file", bounded(file, 200), "", "the log file (a longer path: its last 197 bytes after ...)");
    v("messages", messages, "", "messages written");
    v("dropped", dropped, "", "messages the logger could not keep (a full queue or disk)");
    v("bytes", bytes, "B", "size of the file");
    v("error", bounded(error, 200), "", "why recording stopped; empty while it runs");
  }
  bool operator==(const RecordingStatus&) const = default;
};

/// Agent health, 10 Hz by default.
struct AgentHealth {
  static constexpr MessageType kType = MessageType::agent_health;
  std::uint64_t uptime_ms = 0;
  float cpu_load_pct = 0;
  std::uint64_t rss_bytes = 0;
  float health_rate_hz = 0;
  std::uint32_t commands_applied = 0;
  std::vector<LoopStat> loops;
  LinkCounters link;
  std::string source;
  std::vector<CameraDesc> cameras;
  SetThumbnails thumbnails;
  std::vector<ControllerStatus> controllers;

  template <class V>
  void visit(V& v) {
    v("uptime_ms", uptime_ms, "ms", "time since the agent started");
    v("cpu_load_pct", cpu_load_pct, "%", "agent process CPU over the last second; 100 = one core");
    v("rss_bytes", rss_bytes, "B", "agent resident memory");
    v("health_rate_hz", health_rate_hz, "Hz", "rate this message is sent at");
    v("commands_applied", commands_applied, "",
      "commands applied since start (get_controller, a query, is not counted)");
    v("loops", bounded(loops, 16), "", "the agent's loops");
    v("link", link, "", "the agent's view of the link from the receiver of this message");
    v("source", bounded(source, 64), "",
      "where frames come from: sim:manual (seed 1), dataset:DIR; "
      "empty = none");
    v("cameras", bounded(cameras, 6), "", "the source's cameras");
    v("thumbnails", thumbnails, "", "the thumbnail stream now");
    v("controllers", bounded(controllers, 4), "", "the fuzzy controllers running");
  }
  bool operator==(const AgentHealth&) const = default;
};

/// A command for the agent. Acted on only if authenticated, fresh, addressed to the agent's
/// current session, and not applied before (at-most-once by command_id).
struct Command {
  static constexpr MessageType kType = MessageType::command;
  std::uint32_t command_id = 0;
  std::uint32_t target_session_id = 0;
  CommandKind kind = CommandKind::set_health_rate;
  std::vector<std::uint8_t> body;

  template <class V>
  void visit(V& v) {
    v("command_id", command_id, "", "unique per sender session; retries reuse it");
    v("target_session_id", target_session_id, "", "agent session the command is meant for");
    v("kind", kind, "", "CommandKind");
    v("body", bounded(body, 1200), "", "the kind's parameters, encoded with the same codec");
  }
  bool operator==(const Command&) const = default;
};

/// Body of CommandKind::set_health_rate.
struct SetHealthRate {
  float rate_hz = 10;
  template <class V>
  void visit(V& v) {
    v("rate_hz", rate_hz, "Hz", "AgentHealth rate, 1..50");
  }
  bool operator==(const SetHealthRate&) const = default;
};

/// Body of CommandKind::set_controller: install the definition that arrived as a
/// controller_json transfer with this SHA-256 (the transfer id is a hint; the hash decides), on
/// probation: the agent rolls the slot back by itself when a limit is crossed in the window
/// (ProbationStatus tells how it went; docs/fuzzy.md, "Probation").
struct SetController {
  /// probation_flags bits.
  static constexpr std::uint8_t kRollbackOnTargetLost = 1;
  static constexpr std::uint8_t kRollbackOnLinkLost = 2;

  std::string slot;
  std::uint32_t transfer_id = 0;
  std::vector<std::uint8_t> sha256;
  float probation_s = 10;
  float max_error_rms_px = 120;
  float max_error_px = 80;
  std::uint8_t probation_flags = kRollbackOnTargetLost | kRollbackOnLinkLost;

  template <class V>
  void visit(V& v) {
    v("slot", bounded(slot, 16), "", "pan, tilt or heading");
    v("transfer_id", transfer_id, "", "the sender's transfer that carried the file");
    v("sha256", bounded(sha256, 32), "", "SHA-256 of the file (32 bytes)");
    v("probation_s", probation_s, "s", "probation window, 0..600; 0 = kept at once");
    v("max_error_rms_px", max_error_rms_px, "px",
      "roll back when the slot's error input, RMS over the window so far, is above this (judged "
      "after 1 s of tracking); 0 = no limit");
    v("max_error_px", max_error_px, "px",
      "roll back when the slot's error input's magnitude is above this on 2 tracked frames in a "
      "row (a controller running away); 0 = no limit");
    v("probation_flags", probation_flags, "",
      "roll back when: 1 = the target is lost, 2 = the link is lost (bits)");
  }
  bool operator==(const SetController&) const = default;
};

/// Body of CommandKind::get_controller: send back the file a version of a slot was installed
/// from (a controller_file transfer to the sender).
struct GetController {
  std::string slot;
  std::uint64_t version = 0;

  template <class V>
  void visit(V& v) {
    v("slot", bounded(slot, 16), "", "pan, tilt or heading");
    v("version", version, "", "a version the slot holds; 0 = the running one");
  }
  bool operator==(const GetController&) const = default;
};

/// A controller version a slot holds.
struct HeldVersion {
  std::uint64_t version = 0;
  template <class V>
  void visit(V& v) {
    v("version", version, "", "a version the slot can roll back to");
  }
  bool operator==(const HeldVersion&) const = default;
};

/// Heads a controller_file transfer: which file follows (controller_file.h).
struct ControllerFileInfo {
  std::string slot;
  std::uint64_t version = 0;
  std::uint8_t running = 0;
  std::vector<std::uint8_t> sha256;
  std::vector<HeldVersion> held;
  std::uint32_t file_bytes = 0;

  template <class V>
  void visit(V& v) {
    v("slot", bounded(slot, 16), "", "pan, tilt or heading");
    v("version", version, "", "the version the file was installed as");
    v("running", running, "", "1 = the version running when it was sent");
    v("sha256", bounded(sha256, 32), "", "SHA-256 of the file");
    v("held", bounded(held, 64), "", "every version the slot holds now, oldest first");
    v("file_bytes", file_bytes, "B", "size of the file that follows");
  }
  bool operator==(const ControllerFileInfo&) const = default;
};

/// How the probation of a controller version goes: sent when it starts and ends, and with every
/// AgentHealth while it runs and for 10 s after.
struct ProbationStatus {
  static constexpr MessageType kType = MessageType::probation_status;
  std::string slot;
  std::uint64_t version = 0;
  std::uint64_t fallback_version = 0;
  std::uint8_t state = 0;
  float window_s = 0;
  float time_left_s = 0;
  float error_rms_px = 0;
  std::uint32_t samples = 0;
  std::string reason;

  template <class V>
  void visit(V& v) {
    v("slot", bounded(slot, 16), "", "pan, tilt or heading");
    v("version", version, "", "the version on probation");
    v("fallback_version", fallback_version, "", "what a rollback returns to");
    v("state", state, "",
      "1 on probation, 2 kept, 3 rolled back, 4 ended by the operator (another version or a "
      "rollback)");
    v("window_s", window_s, "s", "the probation window");
    v("time_left_s", time_left_s, "s", "left of the window; 0 once decided");
    v("error_rms_px", error_rms_px, "px", "the slot's error input, RMS over the window so far");
    v("samples", samples, "", "tracked samples in that RMS");
    v("reason", bounded(reason, 200), "", "why it was rolled back, or what the window saw");
  }
  bool operator==(const ProbationStatus&) const = default;
};

/// Body of CommandKind::rollback_controller: run an earlier version again.
struct RollbackController {
  std::string slot;
  std::uint64_t version = 0;

  template <class V>
  void visit(V& v) {
    v("slot", bounded(slot, 16), "", "pan, tilt or heading");
    v("version", version, "", "a version the slot still holds (ControllerStatus.history)");
  }
  bool operator==(const RollbackController&) const = default;
};

/// Body of CommandKind::select_template: the box the operator drew on a thumbnail, in that
/// frame's full-resolution pixels. The agent takes the template from the frame the operator saw
/// (kept in a ring of recent frames) and tracks it forward to the newest one.
struct SelectTemplate {
  std::string camera = "cam_track";
  std::uint64_t frame_sequence = 0;
  std::int64_t stamp_ns = 0;
  float x_px = 0, y_px = 0, width_px = 0, height_px = 0;

  template <class V>
  void visit(V& v) {
    v("camera", bounded(camera, 24), "", "the tracking camera (cam_track)");
    v("frame_sequence", frame_sequence, "", "ThumbnailInfo.frame_sequence of the frame seen");
    v("stamp_ns", stamp_ns, "ns", "ThumbnailInfo.stamp_ns of that frame");
    v("x_px", x_px, "px", "box left, full-resolution pixels");
    v("y_px", y_px, "px", "box top");
    v("width_px", width_px, "px", "box width, >= 8");
    v("height_px", height_px, "px", "box height, >= 8");
  }
  bool operator==(const SelectTemplate&) const = default;
};

/// Body of CommandKind::set_heading_control.
struct SetHeadingControl {
  std::uint8_t enabled = 0;
  template <class V>
  void visit(V& v) {
    v("enabled", enabled, "", "1 = the heading controller turns the vehicle towards the target");
  }
  bool operator==(const SetHeadingControl&) const = default;
};

/// The agent's answer to a Command, sent once per copy of the command received.
struct CommandAck {
  static constexpr MessageType kType = MessageType::command_ack;
  std::uint32_t command_id = 0;
  AckResult result = AckResult::applied;
  std::string reason;

  template <class V>
  void visit(V& v) {
    v("command_id", command_id, "", "the command answered");
    v("result", result, "", "AckResult: applied or rejected");
    v("reason", bounded(reason, 200), "", "why it was rejected; empty when applied");
  }
  bool operator==(const CommandAck&) const = default;
};

/// One slice of a transfer larger than a datagram (thumbnails).
struct Chunk {
  static constexpr MessageType kType = MessageType::chunk;
  std::uint32_t transfer_id = 0;
  std::uint16_t index = 0;
  std::uint16_t count = 0;
  std::uint32_t total_bytes = 0;
  ContentKind content = ContentKind::blob;
  std::vector<std::uint8_t> data;

  template <class V>
  void visit(V& v) {
    v("transfer_id", transfer_id, "", "unique per sender session");
    v("index", index, "", "0-based slice number");
    v("count", count, "", "slices in the transfer, 1..1024");
    v("total_bytes", total_bytes, "B", "size of the whole transfer");
    v("content", content, "", "ContentKind of the whole transfer");
    v("data", bounded(data, kMaxChunkDataBytes), "B", "the slice");
  }
  bool operator==(const Chunk&) const = default;
};

/// A vehicle state: attitude, position, velocity (world NED, body FRD, Euler ZYX).
struct StateEstimate {
  std::uint8_t valid = 0;
  float roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
  float north_m = 0, east_m = 0, down_m = 0;
  float vn_mps = 0, ve_mps = 0, vd_mps = 0;

  template <class V>
  void visit(V& v) {
    v("valid", valid, "", "1 = the fields below hold a state; 0 = none (all zero)");
    v("roll_rad", roll_rad, "rad", "roll, Euler ZYX, body FRD in world NED");
    v("pitch_rad", pitch_rad, "rad", "pitch, Euler ZYX");
    v("yaw_rad", yaw_rad, "rad", "yaw (heading from north towards east), -pi..pi");
    v("north_m", north_m, "m", "position north of the home point");
    v("east_m", east_m, "m", "position east of the home point");
    v("down_m", down_m, "m", "position down (altitude = -down_m)");
    v("vn_mps", vn_mps, "m/s", "velocity north");
    v("ve_mps", ve_mps, "m/s", "velocity east");
    v("vd_mps", vd_mps, "m/s", "velocity down");
  }
  bool operator==(const StateEstimate&) const = default;
};

/// The vehicle as the agent's source reports it, 20 Hz by default: the onboard IMU/EKF state
/// (the paper's "IMU values"), the truth when the source knows it (simulator, datasets with
/// ground truth), and the pan-tilt platform.
struct VehicleState {
  static constexpr MessageType kType = MessageType::vehicle_state;
  std::int64_t stamp_ns = 0;
  StateEstimate onboard;
  StateEstimate truth;
  std::uint8_t pantilt_valid = 0;
  float pan_rad = 0, tilt_rad = 0;
  float pan_cmd = 0, tilt_cmd = 0;

  template <class V>
  void visit(V& v) {
    v("stamp_ns", stamp_ns, "ns", "source time of the newest sample included");
    v("onboard", onboard, "", "the vehicle's own IMU/EKF state");
    v("truth", truth, "", "ground truth (simulator, datasets that have it); valid = 0 otherwise");
    v("pantilt_valid", pantilt_valid, "", "1 = the platform fields below are known");
    v("pan_rad", pan_rad, "rad", "platform pan, positive right");
    v("tilt_rad", tilt_rad, "rad", "platform tilt, positive down");
    v("pan_cmd", pan_cmd, "", "last pan servo command, 0..255");
    v("tilt_cmd", tilt_cmd, "", "last tilt servo command, 0..255");
  }
  bool operator==(const VehicleState&) const = default;
};

/// What precedes the JPEG in a thumbnail_jpeg transfer (protocol/thumbnail.h).
struct ThumbnailInfo {
  std::string camera;
  std::uint64_t frame_sequence = 0;
  std::int64_t stamp_ns = 0;
  std::uint16_t full_width = 0, full_height = 0;
  std::uint16_t width = 0, height = 0;
  std::uint32_t encode_us = 0;
  std::uint32_t jpeg_bytes = 0;

  template <class V>
  void visit(V& v) {
    v("camera", bounded(camera, 24), "", "CameraDesc name");
    v("frame_sequence", frame_sequence, "", "frame number of that camera in the source");
    v("stamp_ns", stamp_ns, "ns", "source time of the frame (what a template selection names)");
    v("full_width", full_width, "px", "the frame's width (selections are in these pixels)");
    v("full_height", full_height, "px", "the frame's height");
    v("width", width, "px", "the thumbnail's width");
    v("height", height, "px", "the thumbnail's height");
    v("encode_us", encode_us, "us", "time from the frame reaching telemetry to this being sent");
    v("jpeg_bytes", jpeg_bytes, "B", "size of the JPEG that follows");
  }
  bool operator==(const ThumbnailInfo&) const = default;
};

/// The tracker and the servoing controllers, every tracking frame (paper §5).
struct TrackingState {
  static constexpr MessageType kType = MessageType::tracking_state;
  std::int64_t stamp_ns = 0;
  std::uint64_t frame_sequence = 0;
  std::uint8_t state = 0;
  float u_px = 0, v_px = 0;
  float box_x_px = 0, box_y_px = 0, box_width_px = 0, box_height_px = 0;
  std::uint16_t features = 0;
  float match_score = 0;
  std::string reason;
  float err_u_px = 0, err_v_px = 0, derr_u_px = 0, derr_v_px = 0;
  float bearing_u_px = 0;
  float pan_move_cnt = 0, tilt_move_cnt = 0, heading_change_rad = 0;
  float pan_cmd = 0, tilt_cmd = 0;
  std::uint8_t heading_enabled = 0, heading_engaged = 0;
  float heading_cmd_rad = 0;
  std::vector<std::uint8_t> pan_rules, tilt_rules, heading_rules;

  template <class V>
  void visit(V& v) {
    v("stamp_ns", stamp_ns, "ns", "source time of the tracking frame");
    v("frame_sequence", frame_sequence, "", "its frame number");
    v("state", state, "", "0 idle (no template), 1 tracking, 2 coasting, 3 lost");
    v("u_px", u_px, "px", "target centre, full-resolution pixels (coasting: predicted)");
    v("v_px", v_px, "px", "target centre, down");
    v("box_x_px", box_x_px, "px", "tracked box left");
    v("box_y_px", box_y_px, "px", "tracked box top");
    v("box_width_px", box_width_px, "px", "tracked box width");
    v("box_height_px", box_height_px, "px", "tracked box height");
    v("features", features, "", "inlier features this frame");
    v("match_score", match_score, "", "ZNCC of the patch against the template, -1..1");
    v("reason", bounded(reason, 64), "", "why not tracking; empty while tracking");
    v("err_u_px", err_u_px, "px",
      "controller input: target minus image centre, + right, less the servo shift still to come");
    v("err_v_px", err_v_px, "px",
      "controller input: target minus image centre, + down, less the servo shift still to come");
    v("derr_u_px", derr_u_px, "px/frame", "controller input: change of err_u_px");
    v("derr_v_px", derr_v_px, "px/frame", "controller input: change of err_v_px");
    v("bearing_u_px", bearing_u_px, "px",
      "heading controller input: the target's bearing from the vehicle's heading (err_u_px plus "
      "the pan's offset from straight ahead)");
    v("pan_move_cnt", pan_move_cnt, "count", "pan controller output this frame");
    v("tilt_move_cnt", tilt_move_cnt, "count", "tilt controller output this frame");
    v("heading_change_rad", heading_change_rad, "rad", "heading controller output this frame");
    v("pan_cmd", pan_cmd, "", "pan servo command now, 0..255");
    v("tilt_cmd", tilt_cmd, "", "tilt servo command now, 0..255");
    v("heading_enabled", heading_enabled, "", "the operator's heading-control switch");
    v("heading_engaged", heading_engaged, "", "1 = the heading controller holds the yaw");
    v("heading_cmd_rad", heading_cmd_rad, "rad", "yaw commanded (valid when engaged)");
    v("pan_rules", bounded(pan_rules, 64), "", "rule firing strengths x 255, table order");
    v("tilt_rules", bounded(tilt_rules, 64), "", "rule firing strengths x 255");
    v("heading_rules", bounded(heading_rules, 64), "", "rule firing strengths x 255");
  }
  bool operator==(const TrackingState&) const = default;
};

/// A point in full-resolution image pixels.
struct PixelPoint {
  std::uint16_t u = 0, v = 0;
  template <class V>
  void visit(V& v_) {
    v_("u", u, "px", "column");
    v_("v", v, "px", "row");
  }
  bool operator==(const PixelPoint&) const = default;
};

/// Attitude from the omni camera (paper §3), every omni frame.
struct AttitudeEstimate {
  static constexpr MessageType kType = MessageType::attitude_estimate;
  std::int64_t stamp_ns = 0;
  std::uint8_t valid = 0;
  std::string reason;
  float roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
  std::uint8_t yaw_valid = 0;
  std::uint16_t points_used = 0;
  float residual_rad = 0;
  float compass_score = 0;
  float ellipse_cx_px = 0, ellipse_cy_px = 0, ellipse_a_px = 0, ellipse_b_px = 0;
  float ellipse_angle_rad = 0;
  std::vector<PixelPoint> skyline;

  template <class V>
  void visit(V& v) {
    v("stamp_ns", stamp_ns, "ns", "source time of the omni frame");
    v("valid", valid, "", "1 = roll and pitch are an estimate; 0 = see reason");
    v("reason", bounded(reason, 64), "", "why not valid");
    v("roll_rad", roll_rad, "rad", "roll from the skyline, body frame");
    v("pitch_rad", pitch_rad, "rad", "pitch from the skyline");
    v("yaw_rad", yaw_rad, "rad",
      "yaw from the visual compass, relative to the first frame, unwrapped");
    v("yaw_valid", yaw_valid, "", "1 = yaw_rad is an estimate");
    v("points_used", points_used, "", "skyline points in the plane fit");
    v("residual_rad", residual_rad, "rad", "RMS angular residual of the fit");
    v("compass_score", compass_score, "", "correlation peak of the compass, 0..1");
    v("ellipse_cx_px", ellipse_cx_px, "px", "fitted skyline ellipse centre u");
    v("ellipse_cy_px", ellipse_cy_px, "px", "fitted skyline ellipse centre v");
    v("ellipse_a_px", ellipse_a_px, "px", "semi-axis along ellipse_angle_rad");
    v("ellipse_b_px", ellipse_b_px, "px", "the other semi-axis");
    v("ellipse_angle_rad", ellipse_angle_rad, "rad", "direction of ellipse_a_px from the u axis");
    v("skyline", bounded(skyline, 64), "", "a sample of the skyline points used");
  }
  bool operator==(const AttitudeEstimate&) const = default;
};

/// Height and motion from the down-looking stereo pair (paper §4), every stereo frame pair.
struct StereoEstimate {
  static constexpr MessageType kType = MessageType::stereo_estimate;
  std::int64_t stamp_ns = 0;
  std::uint8_t valid = 0;
  std::string reason;
  float height_m = 0;
  float x_m = 0, y_m = 0, yaw_rad = 0;
  std::uint8_t motion_valid = 0;
  std::uint16_t matches = 0, inliers = 0;
  float residual_m = 0;

  template <class V>
  void visit(V& v) {
    v("stamp_ns", stamp_ns, "ns", "source time of the frame pair");
    v("valid", valid, "", "1 = height_m is an estimate; 0 = see reason");
    v("reason", bounded(reason, 64), "", "why not valid");
    v("height_m", height_m, "m", "distance from the rig to the ground plane");
    v("x_m", x_m, "m", "ahead, relative to the first frame (its level heading frame)");
    v("y_m", y_m, "m", "right, relative to the first frame");
    v("yaw_rad", yaw_rad, "rad", "relative to the first frame");
    v("motion_valid", motion_valid, "", "1 = x, y, yaw were updated this frame");
    v("matches", matches, "", "left-right matches that passed the double check");
    v("inliers", inliers, "", "points on the fitted ground plane");
    v("residual_m", residual_m, "m", "RMS distance of the inliers to the plane");
  }
  bool operator==(const StereoEstimate&) const = default;
};

using Message =
    std::variant<Heartbeat, AgentHealth, Command, CommandAck, Chunk, VehicleState, TrackingState,
                 AttitudeEstimate, StereoEstimate, RecordingStatus, ProbationStatus>;

/// Enum values a decoder accepts; anything else is a malformed payload.
constexpr bool is_known(Role r) {
  return r >= Role::agent && r <= Role::probe;
}
constexpr bool is_known(CommandKind k) {
  return k >= CommandKind::set_health_rate && k <= CommandKind::get_controller;
}
constexpr bool is_known(AckResult r) {
  return r == AckResult::applied || r == AckResult::rejected;
}
constexpr bool is_known(ContentKind c) {
  return c >= ContentKind::blob && c <= ContentKind::controller_file;
}

const char* to_string(MessageType t);
const char* to_string(CommandKind k);
const char* to_string(Role r);

}  // namespace vireo::protocol
