// Two Links talking over the in-process pair and over UDP loopback, with and without faults, and
// one Link fed hand-made datagrams through a transport the test drives.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>

#include <chrono>
#include <map>
#include <random>
#include <set>

#include "link/link.h"

namespace vireo::link {
namespace {

using namespace std::chrono_literals;
using namespace vireo::protocol;
using ::testing::HasSubstr;
using transport::Transport;

Key key_from(std::uint8_t seed) {
  Key k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(seed * 31 + i);
  return k;
}
const Key kKey = key_from(1);

template <class Pred>
bool run_until(boost::asio::io_context& io, Pred done, std::chrono::milliseconds deadline) {
  const auto end = std::chrono::steady_clock::now() + deadline;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    io.restart();
    io.run_for(2ms);
  }
  return true;
}
void run_for(boost::asio::io_context& io, std::chrono::milliseconds d) {
  run_until(
      io, [] { return false; }, d);
}

std::vector<std::uint8_t> pattern(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> v(n);
  for (auto& b : v) b = static_cast<std::uint8_t>(rng());
  return v;
}

Endpoint loopback(unsigned short port = 0) {
  return {boost::asio::ip::address_v4::loopback(), port};
}

LinkConfig agent_config() {
  LinkConfig c;
  c.role = Role::agent;
  c.vehicle_id = 7;
  c.key = kKey;
  c.heartbeat_period = 50ms;
  c.peer_timeout = 400ms;
  c.accept_new_peers = true;
  c.session_id = 0xA6E17;
  return c;
}
LinkConfig ground_config(const Endpoint& agent) {
  LinkConfig c;
  c.role = Role::ground_station;
  c.vehicle_id = 0;
  c.key = kKey;
  c.heartbeat_period = 50ms;
  c.peer_timeout = 400ms;
  c.fixed_peers = {agent};
  c.session_id = 0x65;
  return c;
}

bool has_event(const std::vector<std::string>& events, const std::string& part) {
  return std::any_of(events.begin(), events.end(),
                     [&](const std::string& e) { return e.find(part) != std::string::npos; });
}

// ---- two Links over a real transport --------------------------------------------------------

enum class Wire { in_process, udp };
std::string wire_name(const ::testing::TestParamInfo<Wire>& p) {
  return p.param == Wire::in_process ? "InProcess" : "Udp";
}

class LinkPair : public ::testing::TestWithParam<Wire> {
 protected:
  // Builds both ends (the ground station's fixed peer is the agent); `agent_faults` and
  // `ground_faults` wrap the sending side of each.
  void make(LinkConfig agent_cfg, LinkConfig ground_cfg = ground_config({}),
            std::optional<transport::Faults> agent_faults = {},
            std::optional<transport::Faults> ground_faults = {}) {
    std::unique_ptr<Transport> a, g;
    if (GetParam() == Wire::in_process) {
      auto pair = transport::make_in_process_pair(io);
      a = std::move(pair.a);
      g = std::move(pair.b);
    } else {
      a = transport::make_udp(io, loopback());
      g = transport::make_udp(io, loopback());
    }
    agent_at = a->local_endpoint();
    if (agent_faults) a = transport::make_fault_injector(io, std::move(a), *agent_faults);
    if (ground_faults) g = transport::make_fault_injector(io, std::move(g), *ground_faults);
    ground_cfg.fixed_peers = {agent_at};
    agent = std::make_unique<Link>(io, std::move(a), agent_cfg);
    ground = std::make_unique<Link>(io, std::move(g), ground_cfg);
    agent->on_event = [this](const std::string& e) { agent_events.push_back(e); };
    ground->on_event = [this](const std::string& e) { ground_events.push_back(e); };
    agent->start();
    ground->start();
  }
  std::optional<PeerStatus> peer_of(const Link& l) {
    const auto ps = l.peers();
    if (ps.size() != 1) return std::nullopt;
    return ps[0];
  }
  bool both_confirmed() {
    auto a = peer_of(*agent);
    auto g = peer_of(*ground);
    return a && g && a->alive && a->confirmed && g->alive && g->confirmed;
  }

  boost::asio::io_context io;
  Endpoint agent_at;
  std::unique_ptr<Link> agent, ground;
  std::vector<std::string> agent_events, ground_events;
};

TEST_P(LinkPair, PeersBecomeAliveConfirmedAndMeasureRtt) {
  make(agent_config());
  ASSERT_TRUE(run_until(
      io,
      [&] {
        auto a = peer_of(*agent);
        auto g = peer_of(*ground);
        return both_confirmed() && a->stats.counters.rtt_ms >= 0 && g->stats.counters.rtt_ms >= 0;
      },
      5s));
  const PeerStatus at_agent = *peer_of(*agent);
  const PeerStatus at_ground = *peer_of(*ground);
  EXPECT_EQ(at_agent.role, Role::ground_station);
  EXPECT_EQ(at_agent.session_id, 0x65u);
  EXPECT_EQ(at_agent.vehicle_id, 0);
  EXPECT_EQ(at_ground.role, Role::agent);
  EXPECT_EQ(at_ground.session_id, 0xA6E17u);
  EXPECT_EQ(at_ground.vehicle_id, 7);
  EXPECT_EQ(at_ground.endpoint, agent_at);
  EXPECT_LT(at_agent.stats.counters.rtt_ms, 1000.f);  // sane; RttFromEchoes checks the arithmetic
  EXPECT_LT(at_ground.stats.counters.rtt_ms, 1000.f);
  EXPECT_GE(at_ground.stats.counters.received, 1u);
  EXPECT_EQ(at_ground.stats.counters.lost, 0u);
  EXPECT_EQ(at_ground.stats.counters.rejected, 0u);
  EXPECT_GE(at_ground.stats.counters.since_heard_ms, 0.f);
  EXPECT_GT(at_ground.stats.rate_hz[static_cast<int>(MessageType::heartbeat)], 0.f);
  EXPECT_TRUE(has_event(ground_events, "agent " + at_ground.endpoint.address().to_string()));
  EXPECT_TRUE(has_event(ground_events, "connected"));
  EXPECT_TRUE(has_event(agent_events, "connected"));

  // Messages other than heartbeats, acks and chunks reach on_message with their header.
  std::vector<Inbound> inbound;
  ground->on_message = [&](const Inbound& in) { inbound.push_back(in); };
  AgentHealth h;
  h.uptime_ms = 1234;
  h.loops.push_back({"attitude", 30, 40, 2});
  agent->broadcast(h);
  ASSERT_TRUE(run_until(
      io, [&] { return !inbound.empty(); }, 2s));
  EXPECT_EQ(std::get<AgentHealth>(inbound[0].message), h);
  EXPECT_EQ(inbound[0].header.type, MessageType::agent_health);
  EXPECT_EQ(inbound[0].header.session_id, 0xA6E17u);
  EXPECT_EQ(inbound[0].from, agent_at);
}

TEST_P(LinkPair, ChunkedTransferCompletesIntactUnderLossDuplicationReordering) {
  const transport::Faults faults{.loss = 0.2, .duplicate = 0.2, .reorder = 0.2, .seed = 3};
  auto a = agent_config();
  a.peer_timeout = 2000ms;
  transport::Faults gf = faults;
  gf.seed = 4;
  make(a, ground_config({}), faults, gf);
  ASSERT_TRUE(run_until(
      io, [&] { return peer_of(*agent) && peer_of(*agent)->alive; }, 5s));

  std::map<std::uint32_t, std::uint32_t> seed_of;
  std::set<std::uint32_t> completed;
  int corrupt = 0, twice = 0;
  ground->on_transfer = [&](const Endpoint& from, Transfer t) {
    EXPECT_EQ(from, agent_at);
    EXPECT_EQ(t.content, ContentKind::thumbnail_jpeg);
    if (t.data != pattern(40000, seed_of.at(t.transfer_id))) ++corrupt;
    if (!completed.insert(t.transfer_id).second) ++twice;
  };
  // 40 kB = 32 chunks: with 20% loss each set survives with probability 0.8^32 = 1/1260, so
  // keep sending frames until a few complete (a lost chunk costs its frame, as designed).
  int sent = 0;
  for (std::uint32_t seed = 1; completed.size() < 3 && sent < 30000; ++seed, ++sent) {
    const auto id = agent->broadcast_transfer(ContentKind::thumbnail_jpeg, pattern(40000, seed));
    seed_of[id] = seed;
    io.restart();
    io.poll();
  }
  run_for(io, 50ms);
  EXPECT_GE(completed.size(), 3u) << "after " << sent << " transfers";
  EXPECT_EQ(corrupt, 0);
  EXPECT_EQ(twice, 0);
  const auto at_ground = *peer_of(*ground);
  EXPECT_EQ(at_ground.transfers.completed, completed.size());
  EXPECT_EQ(at_ground.transfers.rejected, 0u);
  EXPECT_GT(at_ground.stats.counters.duplicated, 0u);
  EXPECT_GT(at_ground.stats.counters.reordered, 0u);
  EXPECT_GT(at_ground.stats.counters.lost, 0u);
  const double loss =
      static_cast<double>(at_ground.stats.counters.lost) /
      static_cast<double>(at_ground.stats.counters.lost + at_ground.stats.counters.received);
  EXPECT_NEAR(loss, 0.2, 0.03);
}

TEST_P(LinkPair, CommandsAreAppliedExactlyOnceUnderLossAndDuplication) {
  const transport::Faults faults{.loss = 0.3, .duplicate = 0.3, .reorder = 0.1, .seed = 8};
  auto g = ground_config({});
  g.command_retry = {30'000'000, 1.5, 200'000'000, 40};
  auto gf = faults;
  gf.seed = 9;
  make(agent_config(), g, faults, gf);

  std::map<std::uint32_t, int> applied_calls;
  std::map<std::uint32_t, float> rate_of;
  agent->on_command = [&](const Endpoint&, const Command& c) -> std::string {
    ++applied_calls[c.command_id];
    auto body = decode_struct<SetHealthRate>(c.body);
    if (!body) return "bad body";
    rate_of[c.command_id] = body->rate_hz;
    return "";
  };
  std::map<std::uint32_t, int> outcomes;
  std::map<std::uint32_t, CommandOutcome::Status> status;
  ground->on_command_outcome = [&](const CommandOutcome& o) {
    ++outcomes[o.command_id];
    status[o.command_id] = o.status;
  };
  ASSERT_TRUE(run_until(
      io, [&] { return peer_of(*ground) && peer_of(*ground)->heard; }, 5s));

  std::map<std::uint32_t, float> sent_rate;
  for (int i = 0; i < 200; ++i) {
    const float rate = 1.f + static_cast<float>(i % 50);
    auto id =
        ground->send_command(CommandKind::set_health_rate, encode_struct(SetHealthRate{rate}));
    ASSERT_TRUE(id);
    sent_rate[*id] = rate;
  }
  ASSERT_TRUE(run_until(
      io, [&] { return outcomes.size() == 200; }, 30s))
      << outcomes.size() << " outcomes";
  run_for(io, 300ms);  // late duplicates and retries still in flight must not apply anything
  EXPECT_EQ(applied_calls.size(), 200u);
  for (const auto& [id, rate] : sent_rate) {
    EXPECT_EQ(applied_calls[id], 1) << "command " << id;
    EXPECT_EQ(outcomes[id], 1) << "command " << id;
    EXPECT_EQ(status[id], CommandOutcome::Status::applied) << "command " << id;
    EXPECT_EQ(rate_of[id], rate) << "command " << id;
  }
  EXPECT_EQ(peer_of(*ground)->commands_pending, 0u);
  EXPECT_GT(peer_of(*agent)->stats.counters.duplicated, 0u);
}

TEST_P(LinkPair, PeerFallsToNotAliveAfterPeerTimeoutOfSilence) {
  auto g = ground_config({});
  g.peer_timeout = 200ms;
  make(agent_config(), g);
  ASSERT_TRUE(run_until(
      io, [&] { return both_confirmed(); }, 5s));
  const auto stopped = std::chrono::steady_clock::now();
  const auto heard_ago =
      std::chrono::duration<double, std::milli>(peer_of(*ground)->stats.counters.since_heard_ms);
  agent->stop();
  ASSERT_TRUE(run_until(
      io, [&] { return !peer_of(*ground)->alive; }, 5s));
  EXPECT_GE(std::chrono::steady_clock::now() - stopped + heard_ago, 200ms);
  const auto status = *peer_of(*ground);
  EXPECT_TRUE(status.heard);
  EXPECT_GE(status.stats.counters.since_heard_ms, 200.f);
  EXPECT_TRUE(has_event(ground_events, "lost: silent for"));
  // A ground station keeps calling its agent while it is lost.
  const auto sent = ground->transport_stats().sent;
  run_for(io, 200ms);
  EXPECT_GT(ground->transport_stats().sent, sent);
}

TEST_P(LinkPair, WrongKeyPeerIsCountedAsBadTagAndNeverActs) {
  auto g = ground_config({});
  g.key = key_from(2);
  int commands = 0, messages = 0;
  make(agent_config(), g);
  agent->on_command = [&](const Endpoint&, const Command&) {
    ++commands;
    return std::string();
  };
  agent->on_message = [&](const Inbound&) { ++messages; };
  ground->on_message = [&](const Inbound&) { ++messages; };
  run_for(io, 400ms);
  EXPECT_TRUE(agent->peers().empty()) << "a peer was learned from unauthenticated traffic";
  const auto unknown = agent->unknown_sources();
  EXPECT_GE(unknown.rejected_by_reason[static_cast<int>(DropReason::bad_tag)], 4u);
  EXPECT_EQ(unknown.counters.rejected,
            unknown.rejected_by_reason[static_cast<int>(DropReason::bad_tag)]);
  EXPECT_EQ(unknown.counters.received, 0u);
  EXPECT_FALSE(ground->send_command(CommandKind::reset_link_stats)) << "no agent was ever heard";
  EXPECT_EQ(commands, 0);
  EXPECT_EQ(messages, 0);
  ASSERT_EQ(ground->peers().size(), 1u);
  EXPECT_FALSE(ground->peers()[0].heard);
}

TEST_P(LinkPair, StoppingFromInsideACallbackIsSafe) {
  make(agent_config());
  int applied = 0;
  agent->on_command = [&](const Endpoint&, const Command&) {
    ++applied;
    agent->stop();  // e.g. a shutdown command: closes the transport under its own handler
    return std::string();
  };
  ASSERT_TRUE(run_until(
      io, [&] { return peer_of(*ground) && peer_of(*ground)->heard; }, 5s));
  ASSERT_TRUE(ground->send_command(CommandKind::reset_link_stats));
  ASSERT_TRUE(run_until(
      io, [&] { return applied == 1; }, 5s));
  const auto sent = agent->transport_stats().sent;
  run_for(io, 200ms);
  EXPECT_EQ(applied, 1);
  EXPECT_LE(agent->transport_stats().sent, sent + 1);  // at most the ack, then silence
  agent.reset();
  run_for(io, 50ms);
}

INSTANTIATE_TEST_SUITE_P(Transports, LinkPair, ::testing::Values(Wire::in_process, Wire::udp),
                         wire_name);

// ---- Links over UDP with a restart ----------------------------------------------------------

TEST(Link, AgentRestartOnTheSameEndpointIsAcceptedAndReported) {
  boost::asio::io_context io;
  auto first = std::make_unique<Link>(io, transport::make_udp(io, loopback()), agent_config());
  const Endpoint agent_at = first->local_endpoint();
  Link ground(io, transport::make_udp(io, loopback()), ground_config(agent_at));
  std::vector<std::string> events;
  std::vector<CommandOutcome> outcomes;
  ground.on_event = [&](const std::string& e) { events.push_back(e); };
  ground.on_command_outcome = [&](const CommandOutcome& o) { outcomes.push_back(o); };
  first->start();
  ground.start();
  ASSERT_TRUE(run_until(
      io,
      [&] {
        auto p = ground.peers();
        return p[0].alive && p[0].confirmed;
      },
      5s));
  ASSERT_EQ(ground.peers()[0].session_id, 0xA6E17u);

  // The agent dies; a command sent meanwhile is addressed to the session that is gone.
  first.reset();
  const auto stale = ground.send_command(CommandKind::reset_link_stats);
  ASSERT_TRUE(stale);
  run_for(io, 100ms);

  auto cfg = agent_config();
  cfg.session_id = 0xB0075;
  Link second(io, transport::make_udp(io, agent_at), cfg);
  int applied = 0;
  second.on_command = [&](const Endpoint&, const Command&) {
    ++applied;
    return std::string();
  };
  second.start();
  ASSERT_TRUE(run_until(
      io,
      [&] {
        auto p = ground.peers();
        return p[0].session_id == 0xB0075u && p[0].alive && p[0].confirmed;
      },
      5s));
  EXPECT_TRUE(has_event(events, "restarted"));
  // The stale command ends without being applied: either the new agent refused it as addressed
  // to another session, or the ground station dropped it on seeing the restart.
  ASSERT_TRUE(run_until(
      io, [&] { return !outcomes.empty(); }, 5s));
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_EQ(outcomes[0].command_id, *stale);
  EXPECT_NE(outcomes[0].status, CommandOutcome::Status::applied);
  EXPECT_THAT(outcomes[0].reason, ::testing::AnyOf(HasSubstr("session"), HasSubstr("restarted")));
  EXPECT_EQ(applied, 0);
  EXPECT_EQ(ground.peers()[0].stats.sessions_seen, 2u);

  // Commands to the new session are applied.
  const auto fresh = ground.send_command(CommandKind::reset_link_stats);
  ASSERT_TRUE(run_until(
      io, [&] { return outcomes.size() == 2; }, 5s));
  EXPECT_EQ(outcomes[1].command_id, *fresh);
  EXPECT_EQ(outcomes[1].status, CommandOutcome::Status::applied);
  EXPECT_EQ(applied, 1);
}

// ---- one Link and datagrams made by hand ---------------------------------------------------

// A transport the test drives: inject() delivers at once, send() records.
class ManualTransport final : public Transport {
 public:
  struct Sent {
    std::vector<std::uint8_t> bytes;
    Endpoint to;
  };
  void start(transport::ReceiveHandler h) override { handler_ = std::move(h); }
  void send(std::span<const std::uint8_t> d, const Endpoint& to) override {
    sent.push_back({{d.begin(), d.end()}, to});
  }
  Endpoint local_endpoint() const override {
    return {boost::asio::ip::make_address("10.0.0.1"), 7000};
  }
  void close() override { handler_ = nullptr; }
  transport::TransportStats stats() const override { return {}; }
  void inject(std::span<const std::uint8_t> d, const Endpoint& from) {
    if (handler_) handler_(d, from);
  }
  std::vector<Sent> sent;

 private:
  transport::ReceiveHandler handler_;
};

// Seals messages as some sender would.
struct RawPeer {
  Authenticator auth;
  Role role;
  std::uint32_t session;
  std::uint32_t seq = 0;
  std::vector<std::uint8_t> seal(const Message& m) {
    Header h;
    h.vehicle_id = 3;
    h.sender = role;
    h.session_id = session;
    h.seq = ++seq;
    h.send_time_ns = system_now_ns();
    std::vector<std::uint8_t> out, scratch;
    seal_message(h, m, auth, out, scratch);
    return out;
  }
};

// Every message the Link sent to `to`, decoded with `key`.
std::vector<Message> sent_to(const ManualTransport& t, const Endpoint& to, const Key& key = kKey) {
  const Authenticator auth(key);
  std::vector<Message> out;
  for (const auto& s : t.sent) {
    if (s.to != to) continue;
    auto o = open(s.bytes, auth);
    if (!o) continue;
    auto m = decode_payload(o->header.type, o->payload);
    if (m) out.push_back(*m);
  }
  return out;
}
std::vector<CommandAck> acks_to(const ManualTransport& t, const Endpoint& to) {
  std::vector<CommandAck> acks;
  for (const Message& m : sent_to(t, to)) {
    if (auto* a = std::get_if<CommandAck>(&m)) acks.push_back(*a);
  }
  return acks;
}

struct ManualAgent {
  boost::asio::io_context io;
  ManualTransport* t = nullptr;
  std::unique_ptr<Link> link;
  std::map<std::uint32_t, int> applied;
  int messages = 0;
  std::vector<std::string> events;
  explicit ManualAgent(LinkConfig cfg = agent_config()) {
    auto owned = std::make_unique<ManualTransport>();
    t = owned.get();
    link = std::make_unique<Link>(io, std::move(owned), cfg);
    link->on_command = [this](const Endpoint&, const Command& c) {
      ++applied[c.command_id];
      return std::string();
    };
    link->on_message = [this](const Inbound&) { ++messages; };
    link->on_event = [this](const std::string& e) { events.push_back(e); };
    link->start();
  }
  int total_applied() const {
    int n = 0;
    for (const auto& [id, k] : applied) n += k;
    return n;
  }
};

const Endpoint kGround{boost::asio::ip::make_address("10.0.0.2"), 5000};
const Endpoint kElsewhere{boost::asio::ip::make_address("10.0.0.66"), 6666};

TEST(Link, RttFromEchoesSubtractsTheHoldTime) {
  ManualAgent agent;
  RawPeer gs{Authenticator(kKey), Role::ground_station, 0x1010};
  agent.t->inject(gs.seal(Heartbeat{0, 0, 0, 0}), kGround);
  // The agent answers with heartbeats once it counts the ground station as alive.
  ASSERT_TRUE(run_until(
      agent.io, [&] { return !agent.t->sent.empty(); }, 2s));
  const Authenticator auth(kKey);
  auto o = open(agent.t->sent.back().bytes, auth);
  ASSERT_TRUE(o.ok());
  ASSERT_EQ(o->header.type, MessageType::heartbeat);
  // Pretend the ground station held the agent's heartbeat for all but 30 ms of the time since.
  const std::int64_t since = system_now_ns() - o->header.send_time_ns;
  agent.t->inject(
      gs.seal(Heartbeat{agent.link->session_id(), o->header.send_time_ns, since - 30'000'000, 1}),
      kGround);
  const auto p = agent.link->peers();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(p[0].confirmed);
  EXPECT_GE(p[0].stats.counters.rtt_ms, 30.f);
  EXPECT_LT(p[0].stats.counters.rtt_ms, 50.f);
  // An echo of a time the agent never sent (or from before a clock step) is not a sample.
  agent.t->inject(
      gs.seal(Heartbeat{agent.link->session_id(), system_now_ns() + 1'000'000'000, 0, 2}), kGround);
  EXPECT_GE(agent.link->peers()[0].stats.counters.rtt_ms, 30.f);
  EXPECT_LT(agent.link->peers()[0].stats.counters.rtt_ms, 50.f);
}

TEST(Link, CommandToAStaleSessionIsRejectedWithAReasonAndNotApplied) {
  ManualAgent agent;
  RawPeer gs{Authenticator(kKey), Role::ground_station, 0x1111};
  agent.t->inject(gs.seal(Heartbeat{agent.link->session_id(), 0, 0, 0}), kGround);
  const Command stale{1, agent.link->session_id() + 1, CommandKind::reset_link_stats, {}};
  agent.t->inject(gs.seal(stale), kGround);
  agent.t->inject(gs.seal(stale), kGround);  // a retry: answered again, still not applied
  auto acks = acks_to(*agent.t, kGround);
  ASSERT_EQ(acks.size(), 2u);
  for (const auto& a : acks) {
    EXPECT_EQ(a.command_id, 1u);
    EXPECT_EQ(a.result, AckResult::rejected);
    EXPECT_THAT(a.reason, HasSubstr("session " + std::to_string(agent.link->session_id() + 1)));
    EXPECT_THAT(a.reason, HasSubstr(std::to_string(agent.link->session_id())));
  }
  EXPECT_EQ(agent.total_applied(), 0);

  // The same id addressed to the right session is applied (the rejection was not remembered).
  agent.t->inject(gs.seal(Command{1, agent.link->session_id(), CommandKind::reset_link_stats, {}}),
                  kGround);
  acks = acks_to(*agent.t, kGround);
  ASSERT_EQ(acks.size(), 3u);
  EXPECT_EQ(acks[2].result, AckResult::applied);
  EXPECT_EQ(agent.applied[1], 1);
}

TEST(Link, AgentWithoutACommandHandlerRejectsCommands) {
  ManualAgent agent;
  agent.link->on_command = nullptr;
  RawPeer gs{Authenticator(kKey), Role::ground_station, 0x1112};
  agent.t->inject(gs.seal(Command{5, agent.link->session_id(), CommandKind::reset_link_stats, {}}),
                  kGround);
  const auto acks = acks_to(*agent.t, kGround);
  ASSERT_EQ(acks.size(), 1u);
  EXPECT_EQ(acks[0].result, AckResult::rejected);
  EXPECT_FALSE(acks[0].reason.empty());
}

TEST(Link, ResetStatsZeroesEveryCounterIncludingLoss) {
  ManualAgent agent;
  RawPeer gs{Authenticator(kKey), Role::ground_station, 0x1213};
  for (int i = 0; i < 10; ++i) {
    agent.t->inject(gs.seal(Heartbeat{}), kGround);
    gs.seq += 2;  // two of every three lost
  }
  agent.t->inject(std::vector<std::uint8_t>(100, 0), kGround);  // rejected: bad_magic
  auto c = agent.link->peers()[0].stats.counters;
  ASSERT_EQ(c.received, 10u);
  ASSERT_EQ(c.lost, 18u);
  ASSERT_EQ(c.rejected, 1u);
  agent.link->reset_stats();
  c = agent.link->peers()[0].stats.counters;
  EXPECT_EQ(c.received, 0u);
  EXPECT_EQ(c.lost, 0u);
  EXPECT_EQ(c.rejected, 0u);
  for (int i = 0; i < 5; ++i) agent.t->inject(gs.seal(Heartbeat{}), kGround);  // no loss
  c = agent.link->peers()[0].stats.counters;
  EXPECT_EQ(c.received, 5u);
  EXPECT_EQ(c.lost, 2u) << "only the gap right before the reset's first packet";
  EXPECT_FLOAT_EQ(c.loss_pct, 2.f / 6.f * 100.f);
}

TEST(Link, WrongRoleIsDroppedOnBothSides) {
  // An "agent" talking to the agent.
  ManualAgent agent;
  RawPeer other_agent{Authenticator(kKey), Role::agent, 0x2222};
  for (int i = 0; i < 5; ++i) {
    agent.t->inject(
        other_agent.seal(Command{1, agent.link->session_id(), CommandKind::reset_link_stats, {}}),
        kElsewhere);
  }
  EXPECT_TRUE(agent.link->peers().empty());
  EXPECT_EQ(
      agent.link->unknown_sources().rejected_by_reason[static_cast<int>(DropReason::wrong_role)],
      5u);
  EXPECT_EQ(agent.total_applied(), 0);
  EXPECT_TRUE(agent.t->sent.empty());

  // A "ground station" answering from the agent's address, to the ground station.
  boost::asio::io_context io;
  auto owned = std::make_unique<ManualTransport>();
  ManualTransport* t = owned.get();
  Link ground(io, std::move(owned), ground_config(kElsewhere));
  int messages = 0;
  ground.on_message = [&](const Inbound&) { ++messages; };
  ground.start();
  RawPeer impostor{Authenticator(kKey), Role::ground_station, 0x3333};
  AgentHealth h;
  for (int i = 0; i < 3; ++i) t->inject(impostor.seal(h), kElsewhere);
  for (int i = 0; i < 2; ++i)
    t->inject(RawPeer{Authenticator(kKey), Role::probe, 9}.seal(h), kElsewhere);
  const auto p = ground.peers();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FALSE(p[0].heard);
  EXPECT_EQ(p[0].stats.rejected_by_reason[static_cast<int>(DropReason::wrong_role)], 5u);
  EXPECT_EQ(messages, 0);
  // The real agent is heard.
  t->inject(RawPeer{Authenticator(kKey), Role::agent, 0x4444}.seal(h), kElsewhere);
  EXPECT_EQ(messages, 1);
}

TEST(Link, GroundStationIgnoresAgentsItWasNotToldAbout) {
  boost::asio::io_context io;
  auto owned = std::make_unique<ManualTransport>();
  ManualTransport* t = owned.get();
  Link ground(io, std::move(owned), ground_config(kElsewhere));
  int messages = 0;
  ground.on_message = [&](const Inbound&) { ++messages; };
  ground.start();
  RawPeer stranger{Authenticator(kKey), Role::agent, 0x5555};
  for (int i = 0; i < 3; ++i) t->inject(stranger.seal(AgentHealth{}), kGround);
  EXPECT_EQ(messages, 0);
  EXPECT_EQ(ground.peers().size(), 1u);
  EXPECT_EQ(ground.unknown_sources().rejected_by_reason[static_cast<int>(DropReason::unknown_peer)],
            3u);
}

TEST(Link, AgentLearnsAtMostMaxPeers) {
  auto cfg = agent_config();
  cfg.max_peers = 2;
  ManualAgent agent(cfg);
  for (std::uint32_t i = 0; i < 4; ++i) {
    RawPeer gs{Authenticator(kKey), Role::ground_station, 0x100 + i};
    const Endpoint from{boost::asio::ip::make_address("10.0.1." + std::to_string(i + 1)), 5000};
    agent.t->inject(gs.seal(Heartbeat{}), from);
  }
  EXPECT_EQ(agent.link->peers().size(), 2u);
  EXPECT_EQ(
      agent.link->unknown_sources().rejected_by_reason[static_cast<int>(DropReason::unknown_peer)],
      2u);
}

TEST(Link, ReplayedCommandIsNeverAppliedTwice) {
  auto cfg = agent_config();
  cfg.peer_timeout = 50ms;
  cfg.peer_forget = 100ms;
  ManualAgent agent(cfg);
  RawPeer gs{Authenticator(kKey), Role::ground_station, 0x6666};
  agent.t->inject(gs.seal(Heartbeat{agent.link->session_id(), 0, 0, 0}), kGround);
  const auto command =
      gs.seal(Command{1, agent.link->session_id(), CommandKind::reset_link_stats, {}});
  agent.t->inject(command, kGround);
  ASSERT_EQ(agent.applied[1], 1);

  // The same datagram again from the same address: a duplicate.
  agent.t->inject(command, kGround);
  EXPECT_EQ(agent.applied[1], 1);
  EXPECT_EQ(agent.link->peers()[0].stats.counters.duplicated, 1u);

  // From another address (an attacker who captured it, or a NAT that moved the port).
  agent.t->inject(command, kElsewhere);
  EXPECT_EQ(agent.applied[1], 1) << "replayed from another address and applied again";

  // After the agent forgot the ground station, from its old address.
  ASSERT_TRUE(run_until(
      agent.io, [&] { return has_event(agent.events, "forgotten"); }, 3s));
  ASSERT_TRUE(run_until(
      agent.io, [&] { return agent.link->peers().empty(); }, 3s));
  agent.t->inject(command, kGround);
  EXPECT_EQ(agent.applied[1], 1) << "replayed after the sender was forgotten and applied again";
  EXPECT_EQ(agent.total_applied(), 1);
}

// Drops everything sent while `muted`.
class MutableTransport final : public Transport {
 public:
  MutableTransport(std::unique_ptr<Transport> inner, const bool& muted)
      : inner_(std::move(inner)), muted_(muted) {}
  void start(transport::ReceiveHandler h) override { inner_->start(std::move(h)); }
  void send(std::span<const std::uint8_t> d, const Endpoint& to) override {
    if (!muted_) inner_->send(d, to);
  }
  Endpoint local_endpoint() const override { return inner_->local_endpoint(); }
  void close() override { inner_->close(); }
  transport::TransportStats stats() const override { return inner_->stats(); }

 private:
  std::unique_ptr<Transport> inner_;
  const bool& muted_;
};

TEST(Link, GroundStationForgottenByTheAgentIsHeardAgainWhenItComesBack) {
  boost::asio::io_context io;
  auto pair = transport::make_in_process_pair(io);
  const Endpoint agent_at = pair.a->local_endpoint();
  auto a = agent_config();
  a.peer_timeout = 100ms;
  a.peer_forget = 300ms;
  auto g = ground_config(agent_at);
  g.peer_timeout = 100ms;
  bool muted = false;
  Link agent(io, std::move(pair.a), a);
  Link ground(io, std::make_unique<MutableTransport>(std::move(pair.b), muted), g);
  std::vector<std::string> agent_events;
  agent.on_event = [&](const std::string& e) { agent_events.push_back(e); };
  agent.start();
  ground.start();
  ASSERT_TRUE(run_until(
      io, [&] { return ground.peers()[0].alive && ground.peers()[0].confirmed; }, 5s));
  // Many datagrams to the ground station, so the agent's sequence numbers are far ahead (more
  // than the 64 of the replay window) of where a fresh start would put them.
  for (int i = 0; i < 200; ++i) agent.broadcast(AgentHealth{});
  run_for(io, 100ms);

  muted = true;  // the radio link goes quiet from the ground station's side
  ASSERT_TRUE(run_until(
      io, [&] { return has_event(agent_events, "forgotten"); }, 5s));
  ASSERT_TRUE(run_until(
      io, [&] { return !ground.peers()[0].alive; }, 5s));
  muted = false;
  ASSERT_TRUE(run_until(
      io, [&] { return ground.peers()[0].alive; }, 3s))
      << "the ground station never heard the agent again; replayed="
      << ground.peers()[0].stats.rejected_by_reason[static_cast<int>(DropReason::replayed)];
  EXPECT_EQ(ground.peers()[0].stats.rejected_by_reason[static_cast<int>(DropReason::replayed)], 0u);
}

TEST(Link, FloodOfGarbageAndMutatedDatagramsNeverActsAndHeartbeatsGoOn) {
  auto cfg = agent_config();
  cfg.max_peers = 4;
  ManualAgent agent(cfg);
  std::mt19937_64 rng(0xF100D);
  RawPeer gs{Authenticator(kKey), Role::ground_station, 0x7777};
  const auto command = [&] {
    return gs.seal(
        Command{gs.seq + 1000, agent.link->session_id(), CommandKind::reset_link_stats, {}});
  };
  std::uint64_t garbage = 0;
  std::size_t heartbeats_before = 0;
  const auto count_heartbeats = [&] {
    std::size_t n = 0;
    for (const Message& m : sent_to(*agent.t, kGround)) n += std::holds_alternative<Heartbeat>(m);
    return n;
  };
  agent.t->inject(gs.seal(Heartbeat{agent.link->session_id(), 0, 0, 0}), kGround);
  run_for(agent.io, 100ms);
  heartbeats_before = count_heartbeats();
  for (int round = 0; round < 20; ++round) {
    for (int i = 0; i < 5000; ++i) {
      std::vector<std::uint8_t> d;
      if (rng() % 2) {
        d.resize(rng() % 1500);
        for (auto& b : d) b = static_cast<std::uint8_t>(rng());
        if (d.size() > 3 && rng() % 2) {
          d[0] = 'V';
          d[1] = 'R';
          d[2] = kProtocolVersion;
        }
      } else {
        d = command();  // a real command, then mutated: never applied
        d[rng() % d.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      }
      const Endpoint from =
          rng() % 4 == 0 ? kGround
                         : Endpoint{boost::asio::ip::address_v4(static_cast<std::uint32_t>(rng())),
                                    static_cast<unsigned short>(rng())};
      agent.t->inject(d, from);
      ++garbage;
    }
    agent.t->inject(gs.seal(Heartbeat{agent.link->session_id(), 0, 0, 0}), kGround);
    agent.io.restart();
    agent.io.run_for(10ms);
  }
  EXPECT_EQ(agent.total_applied(), 0);
  EXPECT_EQ(agent.messages, 0);
  const auto peers = agent.link->peers();
  ASSERT_EQ(peers.size(), 1u) << "unauthenticated traffic created peer state";
  EXPECT_TRUE(peers[0].alive);
  EXPECT_GT(count_heartbeats(), heartbeats_before) << "the agent stopped sending heartbeats";
  // Every datagram is counted once, under a known reason.
  const auto unknown = agent.link->unknown_sources();
  std::uint64_t counted = unknown.counters.rejected + peers[0].stats.counters.rejected +
                          peers[0].stats.counters.duplicated;
  EXPECT_EQ(counted, garbage);
  for (const auto* s : {&unknown, &peers[0].stats}) {
    EXPECT_EQ(s->rejected_by_reason[0], 0u);
    std::uint64_t sum = 0;
    for (auto n : s->rejected_by_reason) sum += n;
    EXPECT_EQ(sum, s->counters.rejected);
  }
  EXPECT_GT(peers[0].stats.rejected_by_reason[static_cast<int>(DropReason::bad_tag)], 1000u);
  // The ground station's real heartbeats were all accepted.
  EXPECT_EQ(peers[0].stats.counters.received, 21u);
}

}  // namespace
}  // namespace vireo::link
