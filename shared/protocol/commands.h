/// @file
/// Command delivery: the sender retries with exponential backoff until acked; the receiver applies
/// each command id at most once and answers every copy with the same ack.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "protocol/schema.h"

namespace vireo::protocol {

struct RetryPolicy {
  std::int64_t first_timeout_ns = 200'000'000;
  double backoff = 2.0;
  std::int64_t max_timeout_ns = 2'000'000'000;
  int max_attempts = 8;
};

/// What became of a command the sender gave up on or got an answer for.
struct CommandOutcome {
  std::uint32_t command_id = 0;
  CommandKind kind = CommandKind::set_health_rate;
  enum class Status { applied, rejected, timed_out } status = Status::timed_out;
  std::string reason;
  int attempts = 0;
};

/// Not thread-safe.
class CommandSender {
 public:
  explicit CommandSender(RetryPolicy policy = {}) : policy_(policy) {}

  /// Queues a command; fills in command_id. The first copy is due at once.
  std::uint32_t submit(Command c, std::int64_t now_ns);
  /// Copies due for (re)sending now; advances their deadlines. Gives up on those out of attempts.
  std::vector<Command> due(std::int64_t now_ns);
  /// Matches an ack to its command; returns the outcome once (later copies return nothing).
  std::optional<CommandOutcome> on_ack(const CommandAck& ack);
  /// Outcomes of commands given up on since the last call.
  std::vector<CommandOutcome> take_timed_out();
  std::size_t pending() const { return pending_.size(); }
  /// Drops everything in flight (the agent restarted: its session id changed); returns their
  /// outcomes, timed_out with `reason`.
  std::vector<CommandOutcome> abandon(const std::string& reason);

 private:
  struct Pending {
    Command command;
    std::int64_t next_ns;
    std::int64_t timeout_ns;
    int attempts = 0;
  };
  RetryPolicy policy_;
  std::uint32_t next_id_ = 1;
  std::map<std::uint32_t, Pending> pending_;
  std::vector<CommandOutcome> timed_out_;
};

/// Receiver side: remembers the last `capacity` command ids and their acks.
/// Not thread-safe.
class CommandLedger {
 public:
  explicit CommandLedger(std::size_t capacity = 1024) : capacity_(capacity) {}

  /// Applies `apply` once per command id; returns the ack to send (the stored one for a repeat).
  /// `apply` returns an empty string when applied, else the reason for rejecting.
  CommandAck handle(const Command& c, const std::function<std::string(const Command&)>& apply);
  std::uint64_t applied() const { return applied_; }
  std::uint64_t repeats() const { return repeats_; }
  void clear() {
    acks_.clear();
    order_.clear();
  }

 private:
  std::size_t capacity_;
  std::unordered_map<std::uint32_t, CommandAck> acks_;
  std::deque<std::uint32_t> order_;
  std::uint64_t applied_ = 0;
  std::uint64_t repeats_ = 0;
};

}  // namespace vireo::protocol
