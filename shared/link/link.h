/// @file
/// One end of an authenticated Vireo link: heartbeats, replay protection, link statistics,
/// chunked transfers and command delivery over any Transport.
///
/// Thread-safety: a Link lives on one io_context. Construct, call and destroy it from the thread
/// that runs that io_context (post from others); every callback runs there too.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "protocol/auth.h"
#include "protocol/chunking.h"
#include "protocol/commands.h"
#include "protocol/frame.h"
#include "protocol/replay.h"
#include "protocol/stats.h"
#include "transport/transport.h"

namespace vireo::link {

using transport::Endpoint;

struct LinkConfig {
  protocol::Role role = protocol::Role::agent;
  std::uint16_t vehicle_id = 1;
  protocol::Key key{};
  std::chrono::milliseconds heartbeat_period{500};
  /// A peer silent for longer than this is reported lost.
  std::chrono::milliseconds peer_timeout{2000};
  /// A peer silent for longer than this is forgotten (only peers learned from traffic).
  std::chrono::milliseconds peer_forget{30000};
  /// Peers contacted whether or not they have spoken (the ground station's agent, `--gs`).
  std::vector<Endpoint> fixed_peers;
  /// Learn new peers from authenticated datagrams (the agent answers whoever holds the key).
  bool accept_new_peers = false;
  std::size_t max_peers = 8;
  protocol::RetryPolicy command_retry;
  /// Session id to use; 0 = a random one (tests pin it).
  std::uint32_t session_id = 0;
};

/// What one end knows of one remote end.
struct PeerStatus {
  Endpoint endpoint;
  bool heard = false;      ///< an authenticated datagram arrived at some point
  bool alive = false;      ///< heard within peer_timeout
  bool confirmed = false;  ///< its heartbeats carry our session id: it hears us too
  protocol::Role role = protocol::Role::agent;
  std::uint16_t vehicle_id = 0;
  std::uint32_t session_id = 0;
  protocol::LinkStats::Snapshot stats;
  protocol::ReassemblyStats transfers;
  std::size_t commands_pending = 0;
};

struct Inbound {
  Endpoint from;
  protocol::Header header;
  protocol::Message message;
};

class Link {
 public:
  Link(boost::asio::io_context& io, std::unique_ptr<transport::Transport> transport,
       LinkConfig config);
  ~Link();
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;

  /// Every authenticated, fresh message other than heartbeats, chunks and acks.
  std::function<void(const Inbound&)> on_message;
  /// A chunked transfer that completed.
  std::function<void(const Endpoint&, protocol::Transfer)> on_transfer;
  /// Applies a command (agent side); returns "" when applied, else the reason to reject it.
  /// Called once per command id, and only for commands addressed to this session.
  std::function<std::string(const Endpoint&, const protocol::Command&)> on_command;
  /// A command of ours was acked or given up on (ground side).
  std::function<void(const protocol::CommandOutcome&)> on_command_outcome;
  /// Human-readable link events for the event log ("agent 127.0.0.1:47800 connected", ...).
  std::function<void(const std::string&)> on_event;

  void start();
  void stop();

  /// Sends `m` to one peer (no-op for an unknown endpoint).
  void send(const Endpoint& to, const protocol::Message& m);
  /// Sends `m` to every live peer (and every fixed peer).
  void broadcast(const protocol::Message& m);
  /// Sends a transfer, chunked, to every live peer. Returns its transfer id.
  std::uint32_t broadcast_transfer(protocol::ContentKind content,
                                   std::span<const std::uint8_t> data);
  /// Sends a transfer, chunked, to one peer. Returns its transfer id.
  std::uint32_t send_transfer(const Endpoint& to, protocol::ContentKind content,
                              std::span<const std::uint8_t> data);
  /// Queues a command for the first agent peer, retried until acked. Returns its id, or nothing
  /// when no agent has been heard yet (its session id is needed to address the command).
  std::optional<std::uint32_t> send_command(protocol::CommandKind kind,
                                            std::vector<std::uint8_t> body = {});

  std::vector<PeerStatus> peers() const;
  /// Zeroes every peer's statistics (the operator's "reset counters").
  void reset_stats();
  /// Rejections from addresses that never sent an authenticated datagram (scans, wrong keys).
  protocol::LinkStats::Snapshot unknown_sources() const;
  std::uint32_t session_id() const { return session_id_; }
  Endpoint local_endpoint() const { return transport_->local_endpoint(); }
  transport::TransportStats transport_stats() const { return transport_->stats(); }

 private:
  struct Peer;
  void receive(std::span<const std::uint8_t> datagram, const Endpoint& from);
  void handle(Peer& p, const protocol::Opened& opened, const protocol::Message& m,
              std::int64_t now_ns);
  void send_to(Peer& p, const protocol::Message& m);
  void tick();
  Peer* find(const Endpoint& e);
  Peer& add_peer(const Endpoint& e, bool fixed);
  void forget_peer(std::map<Endpoint, std::unique_ptr<Peer>>::iterator it);
  protocol::CommandLedger& ledger_for(std::uint32_t sender_session, std::int64_t now_ns);
  void event(const std::string& text);

  std::unique_ptr<transport::Transport> transport_;
  LinkConfig config_;
  protocol::Authenticator auth_;
  std::uint32_t session_id_;
  std::map<Endpoint, std::unique_ptr<Peer>> peers_;
  /// Our last sequence number to peers we forgot: a peer that comes back must see them go on,
  /// or its replay window (which never forgot us) drops everything we send as replayed.
  std::map<Endpoint, std::uint32_t> forgotten_tx_seq_;
  /// At-most-once state per sender session, not per address: a command replayed from another
  /// address, or after its sender was forgotten, finds its id here.
  struct SessionLedger {
    protocol::CommandLedger ledger{1024};
    std::int64_t last_used_ns = 0;
  };
  std::map<std::uint32_t, SessionLedger> ledgers_;
  /// Replay windows per sender session, whatever address a datagram comes from: a capture
  /// replayed from another address (or after its peer was forgotten) is a duplicate here, so it
  /// neither makes a new peer nor gets an answer. Bounded; the least recently heard goes first.
  struct SessionKey {
    protocol::Role role;
    std::uint32_t session_id;
    auto operator<=>(const SessionKey&) const = default;
  };
  struct SessionWindow {
    protocol::ReplayWindow window;
    std::int64_t last_used_ns = 0;
  };
  std::map<SessionKey, SessionWindow> session_windows_;
  protocol::SeqVerdict check_session(const protocol::Header& h, std::int64_t now_ns);
  protocol::LinkStats unknown_;
  boost::asio::steady_timer timer_;
  std::int64_t next_heartbeat_ns_ = 0;
  std::uint32_t next_transfer_id_ = 1;
  std::vector<std::uint8_t> out_, scratch_;
  bool running_ = false;
  std::shared_ptr<bool> alive_ = std::make_shared<bool>(true);
};

/// Nanoseconds of the steady clock (local timing) and of the system clock (header send times).
std::int64_t steady_now_ns();
std::int64_t system_now_ns();

}  // namespace vireo::link
