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

inline constexpr std::uint8_t kProtocolVersion = 1;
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
};

/// Who sent a datagram. Replay state is kept per (role, vehicle id).
enum class Role : std::uint8_t { agent = 1, ground_station = 2, probe = 3 };

enum class CommandKind : std::uint8_t {
  set_health_rate = 1,   ///< body: SetHealthRate
  reset_link_stats = 2,  ///< body: empty
};

enum class AckResult : std::uint8_t { applied = 1, rejected = 2 };

enum class ContentKind : std::uint8_t { blob = 1, thumbnail_jpeg = 2 };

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

  template <class V>
  void visit(V& v) {
    v("uptime_ms", uptime_ms, "ms", "time since the agent started");
    v("cpu_load_pct", cpu_load_pct, "%", "agent process CPU over the last second; 100 = one core");
    v("rss_bytes", rss_bytes, "B", "agent resident memory");
    v("health_rate_hz", health_rate_hz, "Hz", "rate this message is sent at");
    v("commands_applied", commands_applied, "", "commands applied since start");
    v("loops", bounded(loops, 16), "", "the agent's loops");
    v("link", link, "", "the agent's view of the link from the receiver of this message");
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

using Message = std::variant<Heartbeat, AgentHealth, Command, CommandAck, Chunk>;

/// Enum values a decoder accepts; anything else is a malformed payload.
constexpr bool is_known(Role r) {
  return r >= Role::agent && r <= Role::probe;
}
constexpr bool is_known(CommandKind k) {
  return k >= CommandKind::set_health_rate && k <= CommandKind::reset_link_stats;
}
constexpr bool is_known(AckResult r) {
  return r == AckResult::applied || r == AckResult::rejected;
}
constexpr bool is_known(ContentKind c) {
  return c == ContentKind::blob || c == ContentKind::thumbnail_jpeg;
}

const char* to_string(MessageType t);
const char* to_string(Role r);

}  // namespace vireo::protocol
