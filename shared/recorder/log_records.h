/// @file
/// What the recorder logs besides link messages: the flight's events (the "/events" channel,
/// schema "vireo.event") and images as `foxglove.CompressedImage`, the schema Foxglove and
/// Lichtblick show as a picture. docs/log-format.md lists the event kinds and their fields.
///
/// Pure: no I/O.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "protocol/schema.h"

namespace vireo::recorder {

/// The topic of every event.
inline constexpr std::string_view kEventsTopic = "/events";

/// The event kinds, in the order docs/log-format.md describes them.
inline constexpr std::array<std::string_view, 17> kEventKinds = {
    "start",                 // recording started (text: what runs)
    "stop",                  // recording stops (text: why)
    "source_opened",         // text: the source and its cameras
    "source_failed",         // reason: why the source stopped or could not open
    "source_ended",          // the dataset or scenario ran out
    "template_selected",     // camera, frame_stamp_ns, the box (command_id 0: --select)
    "template_released",     // (the command fields)
    "command",               // command_id, command, result, reason
    "controller_installed",  // slot, version, sha256, attachment (the whole file)
    "probation",          // slot, version, result (on_probation, kept, rolled_back, ended), reason
    "link_lost",          // text: the peer
    "link_regained",      // text: the peer
    "target_lost",        // camera, frame_stamp_ns
    "target_reacquired",  // camera, frame_stamp_ns
    "log_dropped",        // text: how many messages the logger dropped since the last one
    "link_event",         // the ground station's link: connecting, connected, lost, restarted
    "operator",           // an operator action in the ground station (text)
};

bool is_event_kind(std::string_view kind);

/// One event. Fields that do not apply to a kind stay empty or 0.
struct LogEvent {
  std::string kind;
  std::string text;  ///< one line for a person
  std::string camera;
  std::int64_t frame_stamp_ns = 0;  ///< the frame it refers to, source time; 0 = none
  double x_px = 0, y_px = 0, width_px = 0, height_px = 0;
  std::uint32_t command_id = 0;
  std::string command;  ///< the CommandKind's name
  std::string result;   ///< command: applied, rejected; probation: kept, rolled_back
  std::string reason;   ///< why it was refused, failed or rolled back
  std::string slot;     ///< a controller slot: pan, tilt, heading
  std::uint64_t version = 0;
  std::string sha256;      ///< hex
  std::string attachment;  ///< the name of the attachment holding the file

  template <class V>
  void visit(V& v) {
    using protocol::bounded;
    v("kind", bounded(kind, 32), "", "what happened (docs/log-format.md lists the kinds)");
    v("text", bounded(text, 512), "", "one line for a person");
    v("camera", bounded(camera, 24), "", "the camera it concerns");
    v("frame_stamp_ns", frame_stamp_ns, "ns", "source time of the frame it refers to; 0 = none");
    v("x_px", x_px, "px", "selected box, left edge, full-resolution pixels");
    v("y_px", y_px, "px", "selected box, top edge");
    v("width_px", width_px, "px", "selected box width");
    v("height_px", height_px, "px", "selected box height");
    v("command_id", command_id, "", "the command's id");
    v("command", bounded(command, 32), "", "the command's kind");
    v("result", bounded(result, 16), "", "applied, rejected, kept, rolled_back");
    v("reason", bounded(reason, 512), "", "why it was refused, failed or rolled back");
    v("slot", bounded(slot, 16), "", "controller slot");
    v("version", version, "", "controller version");
    v("sha256", bounded(sha256, 64), "", "controller file SHA-256, hex");
    v("attachment", bounded(attachment, 128), "", "attachment holding the file");
  }
  bool operator==(const LogEvent&) const = default;
};

/// An encoded image, logged as foxglove.CompressedImage with the log time as its timestamp.
struct CompressedImage {
  std::string frame_id;         ///< the camera
  std::string format = "jpeg";  ///< jpeg, png, webp
  std::vector<std::uint8_t> data;
  bool operator==(const CompressedImage&) const = default;
};

inline constexpr std::string_view kCompressedImageSchema = "foxglove.CompressedImage";

/// The foxglove.CompressedImage JSON Schema (draft 2020-12).
nlohmann::ordered_json compressed_image_schema();
/// `image` as foxglove.CompressedImage JSON: {"timestamp":{"sec","nsec"},"frame_id","data"
/// (base64),"format"}.
nlohmann::ordered_json to_json(const CompressedImage& image, std::int64_t timestamp_ns);

/// RFC 4648 base64, with padding (the JSON encoding of bytes in foxglove's schemas).
std::string base64_encode(const std::vector<std::uint8_t>& bytes);
/// The bytes, or false when `text` is not base64.
bool base64_decode(std::string_view text, std::vector<std::uint8_t>& bytes);

}  // namespace vireo::recorder
