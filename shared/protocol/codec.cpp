#include "protocol/codec.h"

namespace vireo::protocol {

const char* to_string(MessageType t) {
  switch (t) {
    case MessageType::heartbeat:
      return "heartbeat";
    case MessageType::agent_health:
      return "agent_health";
    case MessageType::command:
      return "command";
    case MessageType::command_ack:
      return "command_ack";
    case MessageType::chunk:
      return "chunk";
    case MessageType::vehicle_state:
      return "vehicle_state";
    case MessageType::tracking_state:
      return "tracking_state";
    case MessageType::attitude_estimate:
      return "attitude_estimate";
    case MessageType::stereo_estimate:
      return "stereo_estimate";
    case MessageType::recording_status:
      return "recording_status";
    case MessageType::probation_status:
      return "probation_status";
  }
  return "unknown";
}

const char* to_string(CommandKind k) {
  switch (k) {
    case CommandKind::set_health_rate:
      return "set_health_rate";
    case CommandKind::reset_link_stats:
      return "reset_link_stats";
    case CommandKind::set_thumbnails:
      return "set_thumbnails";
    case CommandKind::set_controller:
      return "set_controller";
    case CommandKind::rollback_controller:
      return "rollback_controller";
    case CommandKind::select_template:
      return "select_template";
    case CommandKind::release_template:
      return "release_template";
    case CommandKind::set_heading_control:
      return "set_heading_control";
    case CommandKind::get_controller:
      return "get_controller";
  }
  return "unknown";
}

const char* to_string(Role r) {
  switch (r) {
    case Role::agent:
      return "agent";
    case Role::ground_station:
      return "ground_station";
    case Role::probe:
      return "probe";
  }
  return "unknown";
}

const char* to_string(DropReason r) {
  switch (r) {
    case DropReason::too_short:
      return "too_short";
    case DropReason::too_large:
      return "too_large";
    case DropReason::bad_magic:
      return "bad_magic";
    case DropReason::bad_version:
      return "bad_version";
    case DropReason::bad_length:
      return "bad_length";
    case DropReason::bad_tag:
      return "bad_tag";
    case DropReason::duplicate:
      return "duplicate";
    case DropReason::replayed:
      return "replayed";
    case DropReason::unknown_type:
      return "unknown_type";
    case DropReason::malformed_payload:
      return "malformed_payload";
    case DropReason::wrong_role:
      return "wrong_role";
    case DropReason::unknown_peer:
      return "unknown_peer";
  }
  return "unknown";
}

MessageType type_of(const Message& m) {
  return std::visit([](const auto& v) { return std::decay_t<decltype(v)>::kType; }, m);
}

void encode_payload(const Message& m, std::vector<std::uint8_t>& out) {
  Writer w(out);
  std::visit([&](const auto& v) { w.put(v); }, m);
}

std::vector<std::uint8_t> encode_payload(const Message& m) {
  std::vector<std::uint8_t> out;
  encode_payload(m, out);
  return out;
}

namespace {
template <class T>
base::Result<Message, DropReason> decode_as(std::span<const std::uint8_t> payload) {
  auto r = decode_struct<T>(payload);
  if (!r) return r.error();
  return Message{std::move(r.value())};
}
}  // namespace

base::Result<Message, DropReason> decode_payload(MessageType type,
                                                 std::span<const std::uint8_t> payload) {
  switch (type) {
    case MessageType::heartbeat:
      return decode_as<Heartbeat>(payload);
    case MessageType::agent_health:
      return decode_as<AgentHealth>(payload);
    case MessageType::command:
      return decode_as<Command>(payload);
    case MessageType::command_ack:
      return decode_as<CommandAck>(payload);
    case MessageType::chunk:
      return decode_as<Chunk>(payload);
    case MessageType::vehicle_state:
      return decode_as<VehicleState>(payload);
    case MessageType::tracking_state:
      return decode_as<TrackingState>(payload);
    case MessageType::attitude_estimate:
      return decode_as<AttitudeEstimate>(payload);
    case MessageType::stereo_estimate:
      return decode_as<StereoEstimate>(payload);
    case MessageType::recording_status:
      return decode_as<RecordingStatus>(payload);
    case MessageType::probation_status:
      return decode_as<ProbationStatus>(payload);
  }
  return DropReason::unknown_type;
}

}  // namespace vireo::protocol
