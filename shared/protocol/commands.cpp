#include "protocol/commands.h"

#include <algorithm>

namespace vireo::protocol {

std::uint32_t CommandSender::submit(Command c, std::int64_t now_ns) {
  c.command_id = next_id_++;
  if (next_id_ == 0) next_id_ = 1;
  const auto id = c.command_id;
  pending_[id] = Pending{std::move(c), now_ns, policy_.first_timeout_ns, 0};
  return id;
}

std::vector<Command> CommandSender::due(std::int64_t now_ns) {
  std::vector<Command> out;
  for (auto it = pending_.begin(); it != pending_.end();) {
    Pending& p = it->second;
    if (now_ns < p.next_ns) {
      ++it;
      continue;
    }
    if (p.attempts >= policy_.max_attempts) {
      timed_out_.push_back({p.command.command_id, p.command.kind, CommandOutcome::Status::timed_out,
                            "no ack", p.attempts});
      it = pending_.erase(it);
      continue;
    }
    ++p.attempts;
    out.push_back(p.command);
    p.next_ns = now_ns + p.timeout_ns;
    p.timeout_ns = std::min<std::int64_t>(static_cast<std::int64_t>(p.timeout_ns * policy_.backoff),
                                          policy_.max_timeout_ns);
    ++it;
  }
  return out;
}

std::optional<CommandOutcome> CommandSender::on_ack(const CommandAck& ack) {
  auto it = pending_.find(ack.command_id);
  if (it == pending_.end()) return std::nullopt;
  CommandOutcome o{ack.command_id, it->second.command.kind,
                   ack.result == AckResult::applied ? CommandOutcome::Status::applied
                                                    : CommandOutcome::Status::rejected,
                   ack.reason, it->second.attempts};
  pending_.erase(it);
  return o;
}

std::vector<CommandOutcome> CommandSender::abandon(const std::string& reason) {
  std::vector<CommandOutcome> out;
  for (auto& [id, p] : pending_) {
    out.push_back({id, p.command.kind, CommandOutcome::Status::timed_out, reason, p.attempts});
  }
  pending_.clear();
  return out;
}

std::vector<CommandOutcome> CommandSender::take_timed_out() {
  std::vector<CommandOutcome> out;
  out.swap(timed_out_);
  return out;
}

CommandAck CommandLedger::handle(const Command& c,
                                 const std::function<std::string(const Command&)>& apply) {
  if (auto it = acks_.find(c.command_id); it != acks_.end()) {
    ++repeats_;
    return it->second;
  }
  std::string reason = apply(c);
  if (reason.size() > 200) reason.resize(200);  // the ack's bound
  CommandAck ack{c.command_id, reason.empty() ? AckResult::applied : AckResult::rejected,
                 std::move(reason)};
  if (ack.result == AckResult::applied) ++applied_;
  if (capacity_ == 0) return ack;
  if (order_.size() >= capacity_) {
    acks_.erase(order_.front());
    order_.pop_front();
  }
  acks_.emplace(c.command_id, ack);
  order_.push_back(c.command_id);
  return ack;
}

}  // namespace vireo::protocol
