/// @file
/// Receive-side link statistics for one remote peer. Time is passed in; no clocks inside.
#pragma once

#include <array>
#include <cstdint>
#include <deque>

#include "protocol/codec.h"
#include "protocol/replay.h"
#include "protocol/schema.h"

namespace vireo::protocol {

inline constexpr int kMessageTypeSlots = 12;  ///< MessageType values 1..11, index 0 unused

/// Everything a link panel shows. Not thread-safe; snapshot() copies out.
class LinkStats {
 public:
  void on_accepted(MessageType type, SeqVerdict verdict, std::size_t bytes, std::int64_t now_ns);
  void on_rejected(DropReason reason, std::int64_t now_ns);
  /// A new round-trip sample from a heartbeat echo.
  void on_rtt(std::int64_t rtt_ns);
  /// Sequence numbers still missing in the sender's current session (from the ReplayWindow).
  void set_missing(std::uint64_t missing_in_session) { missing_now_ = missing_in_session; }

  struct Snapshot {
    LinkCounters counters;
    std::array<float, kMessageTypeSlots> rate_hz{};  ///< by MessageType value, last second
    float rx_bytes_per_s = 0;
    std::uint64_t sessions_seen = 0;
    std::array<std::uint64_t, kDropReasonCount + 1> rejected_by_reason{};  ///< by DropReason value
  };
  Snapshot snapshot(std::int64_t now_ns) const;

 private:
  struct Event {
    std::int64_t t_ns;
    MessageType type;
    std::uint32_t bytes;
  };
  void trim(std::int64_t now_ns) const;

  std::uint64_t received_ = 0;
  std::uint64_t lost_closed_ = 0;  ///< missing counts of sessions that ended
  std::uint64_t missing_now_ = 0;
  std::uint64_t duplicated_ = 0;
  std::uint64_t reordered_ = 0;
  std::uint64_t rejected_ = 0;
  std::uint64_t sessions_ = 0;
  std::array<std::uint64_t, kDropReasonCount + 1> by_reason_{};
  double rtt_ms_ = -1;
  std::int64_t last_heard_ns_ = -1;
  struct Mark {
    std::int64_t t_ns;
    std::uint64_t lost;
    std::uint64_t received;
  };
  std::uint64_t lost() const { return lost_closed_ + missing_now_; }

  mutable std::deque<Event> recent_;  ///< accepted datagrams of the last second
  std::deque<Mark> marks_;            ///< one per second over the last 10 s, for loss_pct
};

}  // namespace vireo::protocol
