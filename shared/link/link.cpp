#include "link/link.h"

#include <algorithm>
#include <cstdio>
#include <random>

namespace vireo::link {

using namespace vireo::protocol;

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::int64_t system_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

namespace {

constexpr auto kTick = std::chrono::milliseconds(50);
constexpr std::int64_t kMaxPlausibleRttNs = 10'000'000'000;
constexpr std::size_t kMaxForgottenPeers = 256;
constexpr std::size_t kMaxSessionLedgers = 32;
constexpr std::size_t kMaxSessionWindows = 64;

std::int64_t ns(std::chrono::milliseconds ms) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(ms).count();
}

std::uint32_t random_session_id() {
  std::random_device rd;
  std::uint32_t id = 0;
  while (id == 0) id = rd();
  return id;
}

std::string text(const Endpoint& e) {
  const auto a = e.address();
  return (a.is_v6() ? "[" + a.to_string() + "]" : a.to_string()) + ":" + std::to_string(e.port());
}

// Which sender roles a receiver takes traffic from.
bool talks_to(Role self, Role sender) {
  return self == Role::agent ? sender != Role::agent : sender == Role::agent;
}

}  // namespace

struct Link::Peer {
  Endpoint endpoint;
  bool fixed = false;
  bool heard = false;
  bool alive = false;
  bool confirmed = false;
  Role role = Role::agent;
  std::uint16_t vehicle_id = 0;
  std::uint32_t session_id = 0;
  std::uint32_t tx_seq = 0;
  std::int64_t last_heard_ns = 0;
  std::int64_t last_bad_tag_event_ns = -1;
  // Echo of the peer's last heartbeat, for its round-trip time.
  std::int64_t echo_send_time_ns = 0;
  std::int64_t echo_received_ns = 0;
  std::uint32_t heartbeats_heard = 0;
  ReplayWindow window;
  std::uint64_t missing_at_reset = 0;  ///< window.missing() when the stats were last zeroed
  LinkStats stats;
  Reassembler reassembler;
  CommandSender sender;

  explicit Peer(RetryPolicy retry) : sender(retry) {}
};

Link::Link(boost::asio::io_context& io, std::unique_ptr<transport::Transport> transport,
           LinkConfig config)
    : transport_(std::move(transport)),
      config_(std::move(config)),
      auth_(config_.key),
      session_id_(config_.session_id ? config_.session_id : random_session_id()),
      timer_(io) {
  for (const Endpoint& e : config_.fixed_peers) add_peer(e, true);
}

Link::~Link() {
  *alive_ = false;
  stop();
}

void Link::start() {
  running_ = true;
  transport_->start(
      [this](std::span<const std::uint8_t> d, const Endpoint& from) { receive(d, from); });
  tick();
}

void Link::stop() {
  if (!running_) return;
  running_ = false;
  timer_.cancel();
  transport_->close();
}

Link::Peer* Link::find(const Endpoint& e) {
  auto it = peers_.find(e);
  return it == peers_.end() ? nullptr : it->second.get();
}

Link::Peer& Link::add_peer(const Endpoint& e, bool fixed) {
  auto p = std::make_unique<Peer>(config_.command_retry);
  p->endpoint = e;
  p->fixed = fixed;
  if (auto it = forgotten_tx_seq_.find(e); it != forgotten_tx_seq_.end()) {
    p->tx_seq = it->second;
    forgotten_tx_seq_.erase(it);
  }
  return *(peers_[e] = std::move(p));
}

void Link::forget_peer(std::map<Endpoint, std::unique_ptr<Peer>>::iterator it) {
  if (forgotten_tx_seq_.size() >= kMaxForgottenPeers)
    forgotten_tx_seq_.erase(forgotten_tx_seq_.begin());
  forgotten_tx_seq_[it->first] = it->second->tx_seq;
  peers_.erase(it);
}

CommandLedger& Link::ledger_for(std::uint32_t sender_session, std::int64_t now) {
  auto it = ledgers_.find(sender_session);
  if (it == ledgers_.end()) {
    if (ledgers_.size() >= kMaxSessionLedgers) {
      ledgers_.erase(std::min_element(ledgers_.begin(), ledgers_.end(), [](auto& a, auto& b) {
        return a.second.last_used_ns < b.second.last_used_ns;
      }));
    }
    it = ledgers_.emplace(sender_session, SessionLedger{}).first;
  }
  it->second.last_used_ns = now;
  return it->second.ledger;
}

SeqVerdict Link::check_session(const Header& h, std::int64_t now) {
  const SessionKey key{h.sender, h.session_id};
  auto it = session_windows_.find(key);
  if (it == session_windows_.end()) {
    if (session_windows_.size() >= kMaxSessionWindows) {
      session_windows_.erase(std::min_element(
          session_windows_.begin(), session_windows_.end(),
          [](auto& a, auto& b) { return a.second.last_used_ns < b.second.last_used_ns; }));
    }
    it = session_windows_.emplace(key, SessionWindow{}).first;
  }
  it->second.last_used_ns = now;
  return it->second.window.check_and_mark(h.session_id, h.seq, h.send_time_ns);
}

void Link::event(const std::string& line) {
  if (on_event) on_event(line);
}

void Link::receive(std::span<const std::uint8_t> datagram, const Endpoint& from) {
  const std::int64_t now = steady_now_ns();
  Peer* p = find(from);
  auto opened = open(datagram, auth_);
  if (!opened) {
    if (!p) {
      unknown_.on_rejected(opened.error(), now);
      return;
    }
    p->stats.on_rejected(opened.error(), now);
    // Say it once per 10 s, not per datagram: a wrong key would flood the log.
    if (opened.error() == DropReason::bad_tag &&
        (p->last_bad_tag_event_ns < 0 || now - p->last_bad_tag_event_ns > 10'000'000'000)) {
      p->last_bad_tag_event_ns = now;
      event("datagrams from " + text(from) + " fail authentication (wrong key or tampered)");
    }
    return;
  }
  const Header& h = opened->header;
  if (!talks_to(config_.role, h.sender)) {
    (p ? p->stats : unknown_).on_rejected(DropReason::wrong_role, now);
    return;
  }
  auto decoded = decode_payload(h.type, opened->payload);
  if (!decoded) {
    (p ? p->stats : unknown_).on_rejected(decoded.error(), now);
    return;
  }
  // Freshness is a property of the sender's session, not of the address it arrives from.
  if (const SeqVerdict seen = check_session(h, now); !accepted(seen)) {
    (p ? p->stats : unknown_)
        .on_rejected(seen == SeqVerdict::duplicate ? DropReason::duplicate : DropReason::replayed,
                     now);
    return;
  }
  if (!p) {
    if (!config_.accept_new_peers || peers_.size() >= config_.max_peers) {
      unknown_.on_rejected(DropReason::unknown_peer, now);
      return;
    }
    p = &add_peer(from, false);
  }
  const SeqVerdict verdict = p->window.check_and_mark(h.session_id, h.seq, h.send_time_ns);
  if (verdict == SeqVerdict::duplicate) {
    p->stats.on_rejected(DropReason::duplicate, now);
    return;
  }
  if (verdict == SeqVerdict::too_old) {
    p->stats.on_rejected(DropReason::replayed, now);
    return;
  }
  if (verdict == SeqVerdict::new_session) {
    if (p->heard) {
      event(std::string(to_string(h.sender)) + " " + text(from) +
            " restarted (new session); its old commands and transfers are dropped");
    }
    for (const CommandOutcome& o : p->sender.abandon("the agent restarted before acking")) {
      if (on_command_outcome) on_command_outcome(o);
    }
    p->reassembler = Reassembler{};
    p->confirmed = false;
    p->heartbeats_heard = 0;
    p->missing_at_reset = 0;  // the window starts counting afresh
  }
  p->stats.on_accepted(h.type, verdict, datagram.size(), now);
  const std::uint64_t missing = p->window.missing();
  p->stats.set_missing(missing > p->missing_at_reset ? missing - p->missing_at_reset : 0);
  p->heard = true;
  p->last_heard_ns = now;
  p->role = h.sender;
  p->vehicle_id = h.vehicle_id;
  p->session_id = h.session_id;
  handle(*p, *opened, decoded.value(), now);
}

void Link::handle(Peer& p, const Opened& opened, const Message& m, std::int64_t now) {
  if (const auto* hb = std::get_if<Heartbeat>(&m)) {
    p.echo_send_time_ns = opened.header.send_time_ns;
    p.echo_received_ns = now;
    ++p.heartbeats_heard;
    p.confirmed = hb->peer_session_id == session_id_;
    if (p.confirmed && hb->echo_send_time_ns != 0) {
      const std::int64_t rtt = system_now_ns() - hb->echo_send_time_ns - hb->echo_hold_ns;
      if (rtt >= 0 && rtt < kMaxPlausibleRttNs) p.stats.on_rtt(rtt);
    }
    return;
  }
  if (const auto* c = std::get_if<Command>(&m)) {
    if (config_.role != Role::agent) return;
    if (c->target_session_id != session_id_) {
      // Stale: meant for an earlier run of this agent (or a replay from one). Never applied.
      send_to(p, CommandAck{c->command_id, AckResult::rejected,
                            "addressed to agent session " + std::to_string(c->target_session_id) +
                                ", this agent runs session " + std::to_string(session_id_)});
      return;
    }
    const CommandAck ack =
        ledger_for(opened.header.session_id, now).handle(*c, [&](const Command& cmd) {
          return on_command ? on_command(p.endpoint, cmd) : std::string("agent takes no commands");
        });
    send_to(p, ack);
    return;
  }
  if (const auto* ack = std::get_if<CommandAck>(&m)) {
    if (auto outcome = p.sender.on_ack(*ack); outcome && on_command_outcome) {
      on_command_outcome(*outcome);
    }
    return;
  }
  if (const auto* chunk = std::get_if<Chunk>(&m)) {
    if (auto t = p.reassembler.add(*chunk, now); t && on_transfer)
      on_transfer(p.endpoint, std::move(*t));
    return;
  }
  if (on_message) on_message({p.endpoint, opened.header, m});
}

void Link::send_to(Peer& p, const Message& m) {
  Header h;
  h.vehicle_id = config_.vehicle_id;
  h.sender = config_.role;
  h.session_id = session_id_;
  h.seq = ++p.tx_seq;
  h.send_time_ns = system_now_ns();
  seal_message(h, m, auth_, out_, scratch_);
  transport_->send(out_, p.endpoint);
}

void Link::send(const Endpoint& to, const Message& m) {
  if (Peer* p = find(to)) send_to(*p, m);
}

void Link::broadcast(const Message& m) {
  for (auto& [e, p] : peers_) {
    if (p->fixed || p->alive) send_to(*p, m);
  }
}

std::uint32_t Link::broadcast_transfer(ContentKind content, std::span<const std::uint8_t> data) {
  const std::uint32_t id = next_transfer_id_++;
  for (const Chunk& c : split(id, content, data)) broadcast(c);
  return id;
}

std::uint32_t Link::send_transfer(const Endpoint& to, ContentKind content,
                                  std::span<const std::uint8_t> data) {
  const std::uint32_t id = next_transfer_id_++;
  for (const Chunk& c : split(id, content, data)) send(to, c);
  return id;
}

std::optional<std::uint32_t> Link::send_command(CommandKind kind, std::vector<std::uint8_t> body) {
  for (auto& [e, p] : peers_) {
    if (p->role != Role::agent || !p->heard) continue;
    Command c;
    c.kind = kind;
    c.body = std::move(body);
    const std::int64_t now = steady_now_ns();
    const std::uint32_t id = p->sender.submit(std::move(c), now);
    for (Command& due : p->sender.due(now)) {
      due.target_session_id = p->session_id;
      send_to(*p, due);
    }
    return id;
  }
  return std::nullopt;
}

void Link::tick() {
  if (!running_) return;
  const std::int64_t now = steady_now_ns();
  for (auto it = peers_.begin(); it != peers_.end();) {
    Peer& p = *it->second;
    const std::int64_t silent = now - p.last_heard_ns;
    const bool alive = p.heard && silent <= ns(config_.peer_timeout);
    const std::string who = std::string(to_string(p.role)) + " " + text(p.endpoint);
    if (alive && !p.alive) event(who + " connected (session " + std::to_string(p.session_id) + ")");
    if (!alive && p.alive) {
      char seconds[32];
      std::snprintf(seconds, sizeof seconds, "%.1f", static_cast<double>(silent) / 1e9);
      event(who + " lost: silent for " + seconds + " s");
    }
    p.alive = alive;
    if (!p.fixed && p.heard && silent > ns(config_.peer_forget)) {
      event(who + " forgotten after " + std::to_string(config_.peer_forget.count() / 1000) +
            " s of silence");
      auto gone = it++;
      forget_peer(gone);
      continue;
    }
    for (Command& c : p.sender.due(now)) {
      c.target_session_id = p.session_id;
      send_to(p, c);
    }
    for (const CommandOutcome& o : p.sender.take_timed_out()) {
      if (on_command_outcome) on_command_outcome(o);
    }
    p.reassembler.expire(now);
    ++it;
  }
  if (now >= next_heartbeat_ns_) {
    next_heartbeat_ns_ = now + ns(config_.heartbeat_period);
    for (auto& [e, p] : peers_) {
      if (!p->fixed && !p->alive) continue;
      Heartbeat hb;
      hb.peer_session_id = p->session_id;
      hb.echo_send_time_ns = p->echo_send_time_ns;
      hb.echo_hold_ns = p->echo_send_time_ns ? now - p->echo_received_ns : 0;
      hb.heartbeats_heard = p->heartbeats_heard;
      send_to(*p, hb);
    }
  }
  timer_.expires_after(kTick);
  // A tick already queued when the Link is destroyed must not run.
  timer_.async_wait([this, alive = alive_](const boost::system::error_code& error) {
    if (!error && *alive) tick();
  });
}

std::vector<PeerStatus> Link::peers() const {
  const std::int64_t now = steady_now_ns();
  std::vector<PeerStatus> out;
  for (const auto& [e, p] : peers_) {
    PeerStatus s;
    s.endpoint = e;
    s.heard = p->heard;
    s.alive = p->alive;
    s.confirmed = p->confirmed;
    s.role = p->role;
    s.vehicle_id = p->vehicle_id;
    s.session_id = p->session_id;
    s.stats = p->stats.snapshot(now);
    s.transfers = p->reassembler.stats();
    s.commands_pending = p->sender.pending();
    out.push_back(std::move(s));
  }
  return out;
}

void Link::reset_stats() {
  for (auto& [e, p] : peers_) {
    p->stats = LinkStats{};
    p->missing_at_reset = p->window.missing();
  }
  unknown_ = LinkStats{};
}

LinkStats::Snapshot Link::unknown_sources() const {
  return unknown_.snapshot(steady_now_ns());
}

}  // namespace vireo::link
