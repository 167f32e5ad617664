// The fuzz bar of issue 2: a running agent keeps its ground-station link, its heartbeats and its
// memory while at least 100,000 random and mutated datagrams hit its port, and acts on none.
//
// The test is a ground station (a real vireo::link::Link) plus a blaster socket. Every datagram
// that reaches the agent's socket must show up in the agent's own counters: its exit summary
// (unknown sources by reason, the socket's datagram count) and, for what comes from the ground
// station's address, AgentHealth.link. Kernel drops are read from /proc/net/udp, so the count of
// datagrams that really arrived is known, not guessed.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "agent/agent_process.h"
#include "agent/ground_station.h"
#include "protocol/auth.h"
#include "protocol/codec.h"
#include "protocol/frame.h"

namespace {

using namespace std::chrono_literals;
using namespace vireo;
using namespace vireo::protocol;
using namespace vireo::testing;
using Bytes = std::vector<std::uint8_t>;
// The first values this protocol version does not know (the blast must use unknown ones).
constexpr int kFirstUnknownKind = static_cast<int>(CommandKind::get_controller) + 1;
constexpr std::uint8_t kFirstUnknownType =
    static_cast<std::uint8_t>(MessageType::probation_status) + 1;
static_assert(std::variant_size_v<vireo::protocol::Message> == 11,
              "a new message type: kFirstUnknownType moves past it");

constexpr int kForeignDatagrams = 100'000;  // from the blaster's socket
constexpr int kFromGroundStation = 5'000;   // replays and garbage from the ground station's socket
// The bar is for the agent as shipped. Built with AddressSanitizer (the asan preset), the agent
// also keeps freed memory in quarantine and shadow pages for all of it, which is not its own
// footprint: there the limit only guards against unbounded growth.
#if defined(__SANITIZE_ADDRESS__)
#define VIREO_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VIREO_TEST_ASAN 1
#endif
#endif
#ifdef VIREO_TEST_ASAN
constexpr std::uint64_t kRssLimit = 256ull << 20;
#else
constexpr std::uint64_t kRssLimit = 50ull << 20;
#endif

// ---------------------------------------------------------------------------------------------
// The agent's socket as the kernel sees it (/proc/net/udp): queued bytes and datagrams dropped
// because the receive buffer was full.
struct SocketCounters {
  bool found = false;
  std::uint64_t rx_queue = 0;
  std::uint64_t drops = 0;
};

SocketCounters udp_socket(std::uint16_t port) {
  std::ifstream in("/proc/net/udp");
  std::string line;
  std::getline(in, line);  // header
  char wanted[16];
  std::snprintf(wanted, sizeof wanted, "0100007F:%04X", port);
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string sl, local, remote, st, queues;
    f >> sl >> local >> remote >> st >> queues;
    if (local != wanted) continue;
    SocketCounters c;
    c.found = true;
    c.rx_queue = std::stoull(queues.substr(queues.find(':') + 1), nullptr, 16);
    std::string field, last;
    while (f >> field) last = field;
    c.drops = std::stoull(last);
    return c;
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// Bad datagrams. Everything is derived from a fixed seed, so a failure replays.
class Mutator {
 public:
  Mutator(const Key& key, std::vector<Bytes> captured, std::uint64_t seed)
      : right_(key), wrong_(random_key(seed)), captured_(std::move(captured)), rng_(seed) {}

  enum Kind {
    random_bytes,
    random_after_header,  // a plausible header, random payload and tag
    replayed,             // a datagram the ground station sent earlier, byte for byte
    wrong_key,
    truncated,
    bit_flipped,
    wrong_version,
    wrong_role,
    unknown_type,
    malformed_payload,
    oversized,
    kKinds
  };
  static const char* name(int k) {
    static const char* names[] = {
        "random_bytes", "random_after_header", "replayed",      "wrong_key",
        "truncated",    "bit_flipped",         "wrong_version", "wrong_role",
        "unknown_type", "malformed_payload",   "oversized"};
    return names[k];
  }

  Bytes make(int kind) {
    switch (kind) {
      case random_bytes:
        return random(uniform(0, 2000));
      case random_after_header: {
        Bytes d = random(uniform(kHeaderBytes + kTagBytes, kMaxDatagramBytes));
        d[0] = 'V';
        d[1] = 'R';
        d[2] = kProtocolVersion;
        d[7] = 0;
        const auto len = static_cast<std::uint16_t>(d.size() - kHeaderBytes - kTagBytes);
        std::memcpy(&d[8], &len, 2);
        return d;
      }
      case replayed:
        return captured_[uniform(0, captured_.size() - 1)];
      case wrong_key:
        return sealed(wrong_, Role::ground_station);
      case truncated: {
        Bytes d = uniform(0, 1) ? captured_[uniform(0, captured_.size() - 1)]
                                : sealed(right_, Role::ground_station);
        d.resize(uniform(0, d.size() - 1));
        return d;
      }
      case bit_flipped: {
        Bytes d = uniform(0, 1) ? captured_[uniform(0, captured_.size() - 1)]
                                : sealed(right_, Role::ground_station);
        const Bytes original = d;
        const int flips = static_cast<int>(uniform(1, 4));
        // Flipping the same bit twice would give back a valid datagram: flip until it differs.
        for (int i = 0; i < flips || d == original; ++i) {
          d[uniform(0, d.size() - 1)] ^= static_cast<std::uint8_t>(1u << uniform(0, 7));
        }
        return d;
      }
      case wrong_version: {
        Bytes d = sealed(right_, Role::ground_station);
        static const std::uint8_t versions[] = {0, 1, 3, 0x7f, 0xff};  // never kProtocolVersion
        static_assert(kProtocolVersion == 2, "pick wrong versions around the current one");
        d[2] = versions[uniform(0, 4)];
        retag(d);  // only the version is wrong
        return d;
      }
      case wrong_role: {
        // The agent takes nothing from another agent; roles outside the enum are malformed.
        static const std::uint8_t roles[] = {static_cast<std::uint8_t>(Role::agent), 0, 4, 0xff};
        Bytes d = sealed(right_, Role::ground_station);
        d[6] = roles[uniform(0, 3)];
        retag(d);
        return d;
      }
      case unknown_type: {
        Bytes d = sealed(right_, Role::ground_station);
        static const std::uint8_t types[] = {0, kFirstUnknownType, kFirstUnknownType + 1, 0x80,
                                             0xff};
        d[3] = types[uniform(0, 4)];
        retag(d);
        return d;
      }
      case malformed_payload:
        return malformed();
      case oversized: {
        Bytes d = sealed(right_, Role::ground_station);
        const std::size_t n = uniform(kMaxDatagramBytes + 1, 2000);
        const Bytes tail = random(n - d.size());
        d.insert(d.end(), tail.begin(), tail.end());
        return d;
      }
    }
    return {};
  }

  Bytes next() {
    // Weights: most of the blast is cheap garbage; every kind is well represented.
    static const int weights[kKinds] = {30, 8, 10, 8, 8, 10, 5, 5, 5, 6, 5};
    std::discrete_distribution<int> pick(std::begin(weights), std::end(weights));
    const int k = pick(rng_);
    ++made_[k];
    return make(k);
  }
  const std::map<int, int>& made() const { return made_; }

 private:
  static Key random_key(std::uint64_t seed) {
    std::mt19937_64 r(seed ^ 0x5eed);
    Key k{};
    for (auto& b : k) b = static_cast<std::uint8_t>(r());
    return k;
  }
  std::size_t uniform(std::size_t lo, std::size_t hi) {
    return std::uniform_int_distribution<std::size_t>(lo, hi)(rng_);
  }
  Bytes random(std::size_t n) {
    Bytes d(n);
    for (auto& b : d) b = static_cast<std::uint8_t>(rng_());
    return d;
  }
  Header header(Role role) {
    Header h;
    h.vehicle_id = 1;
    h.sender = role;
    h.session_id = static_cast<std::uint32_t>(uniform(1, 0xffffffff));
    h.seq = static_cast<std::uint32_t>(uniform(1, 1000));
    h.send_time_ns = link::system_now_ns();
    return h;
  }
  // A message of a random type with random content, as a well-formed payload.
  Message message() {
    switch (uniform(0, 4)) {
      case 0:
        return Heartbeat{static_cast<std::uint32_t>(rng_()), static_cast<std::int64_t>(rng_()), 0,
                         static_cast<std::uint32_t>(rng_())};
      case 1: {
        AgentHealth h;
        h.uptime_ms = rng_();
        h.loops.resize(uniform(0, 3));
        for (auto& l : h.loops) l.name = "loop";
        h.link.rejected_by_reason.resize(uniform(0, 5));
        return h;
      }
      case 2: {
        Command c;
        c.command_id = static_cast<std::uint32_t>(rng_());
        c.target_session_id = static_cast<std::uint32_t>(rng_());
        c.kind = CommandKind::set_health_rate;
        c.body = encode_struct(SetHealthRate{1});
        return c;
      }
      case 3:
        return CommandAck{static_cast<std::uint32_t>(rng_()), AckResult::rejected, "no"};
      default: {
        Chunk c;
        c.count = 1;
        c.data = random(uniform(0, 1000));
        c.total_bytes = static_cast<std::uint32_t>(c.data.size());
        return c;
      }
    }
  }
  Bytes sealed(const Authenticator& auth, Role role) {
    Bytes out, scratch;
    seal_message(header(role), message(), auth, out, scratch);
    return out;
  }
  void retag(Bytes& d) {
    const Tag t = right_.tag({d.data(), d.size() - kTagBytes});
    std::memcpy(d.data() + d.size() - kTagBytes, t.data(), kTagBytes);
  }
  // Authenticated with the right key but undecodable, by construction: a strict prefix of a valid
  // payload, a valid payload with trailing bytes, or an enum value outside its range.
  Bytes malformed() {
    Message m = message();
    Bytes payload = encode_payload(m);
    switch (uniform(0, 2)) {
      case 0:
        if (!payload.empty()) {
          payload.resize(uniform(0, payload.size() - 1));
          break;
        }
        [[fallthrough]];
      case 1:
        payload.push_back(static_cast<std::uint8_t>(rng_()));
        break;
      default:
        m = Command{1, 1, static_cast<CommandKind>(uniform(kFirstUnknownKind, 255)), {}};
        payload = encode_payload(m);
        break;
    }
    Header h = header(Role::ground_station);
    h.type = type_of(m);
    Bytes out;
    seal(h, payload, right_, out);
    return out;
  }

  Authenticator right_;
  Authenticator wrong_;
  std::vector<Bytes> captured_;
  std::mt19937_64 rng_;
  std::map<int, int> made_;
};

// ---------------------------------------------------------------------------------------------
// The agent's exit summary: "unknown sources: rejected N, duplicated D (bad_magic 3, ...)",
// "peer ROLE HOST:PORT: received R, lost L, duplicated D, rejected J (...)", "socket: received S".
struct Summary {
  std::uint64_t unknown_rejected = 0;
  std::uint64_t unknown_duplicated = 0;
  std::map<std::string, std::uint64_t> unknown_by_reason;
  struct PeerLine {
    std::string who;
    std::uint64_t received = 0, duplicated = 0, rejected = 0;
  };
  std::vector<PeerLine> peers;
  std::uint64_t socket_received = 0;
  bool complete = false;
};

Summary parse_summary(const std::string& log) {
  Summary s;
  int found = 0;
  for (const std::string& line : lines_of(log)) {
    if (line.find("unknown sources: rejected ") != std::string::npos) {
      s.unknown_rejected = number_after(line, "rejected ").value_or(0);
      s.unknown_duplicated = number_after(line, "duplicated ").value_or(0);
      // " (bad_magic 3, bad_tag 5)"
      const std::size_t open = line.find(" (");
      const std::size_t close = line.rfind(')');
      if (open != std::string::npos && close != std::string::npos && close > open) {
        std::istringstream reasons(line.substr(open + 2, close - open - 2));
        std::string name, count;
        while (reasons >> name >> count) {
          if (!count.empty() && count.back() == ',') count.pop_back();
          s.unknown_by_reason[name] = std::stoull(count);
        }
      }
      ++found;
    } else if (const std::size_t at = line.find("] peer "); at != std::string::npos) {
      const std::size_t colon = line.find(": received ", at);
      if (colon == std::string::npos) continue;
      s.peers.push_back({line.substr(at + 7, colon - at - 7),
                         number_after(line, ": received ").value_or(0),
                         number_after(line, ", duplicated ").value_or(0),
                         number_after(line, ", rejected ").value_or(0)});
    } else if (auto n = number_after(line, "socket: received ")) {
      s.socket_received = *n;
      ++found;
    }
  }
  s.complete = found == 2;
  return s;
}

TEST(VireoAgentUnderFire, KeepsItsLinkAndMemoryAndActsOnNothing) {
  TempDir dir;
  auto key = generate_key_file(dir / "link.key");
  ASSERT_TRUE(key.ok()) << key.error();
  AgentProcess agent({"--key", (dir / "link.key").string(), "--listen", "127.0.0.1:0"});
  const std::uint16_t port = agent.wait_for_port();
  ASSERT_NE(port, 0) << agent.stderr_text();
  ASSERT_TRUE(udp_socket(port).found) << "no /proc/net/udp entry for port " << port;
  const link::Endpoint agent_at(boost::asio::ip::make_address("127.0.0.1"), port);

  GroundStation gs(agent_at, key.value());
  ASSERT_TRUE(gs.wait_connected(3s)) << agent.stderr_text();

  // One real command, applied: its datagram is among those replayed below.
  const auto applied =
      gs.command(CommandKind::set_health_rate, encode_struct(SetHealthRate{10}), 3s);
  ASSERT_TRUE(applied.has_value());
  ASSERT_EQ(applied->status, CommandOutcome::Status::applied) << applied->reason;
  ASSERT_TRUE(gs.wait_health(
      0, [](const AgentHealth& h) { return h.commands_applied == 1; }, 2s));
  std::this_thread::sleep_for(1200ms);  // a few more heartbeats to replay
  std::vector<Bytes> captured = gs.sent();
  const auto commands = std::count_if(captured.begin(), captured.end(), [](const Bytes& d) {
    return d.size() > 3 && d[3] == static_cast<std::uint8_t>(MessageType::command);
  });
  ASSERT_GE(commands, 1);
  ASSERT_GE(captured.size(), 3u);

  const auto before = gs.last_health();
  ASSERT_TRUE(before.has_value());
  const SocketCounters socket_before = udp_socket(port);

  // The blaster: another socket on loopback, in bursts with short pauses. The pause adapts to
  // what the kernel says: drops on the agent's socket slow it down.
  const int blaster = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(blaster, 0);
  sockaddr_in self{};
  self.sin_family = AF_INET;
  self.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(blaster, reinterpret_cast<sockaddr*>(&self), sizeof self), 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);

  Mutator foreign(key.value(), captured, 20260101);
  std::atomic<bool> blasting{true};
  std::atomic<int> foreign_sent{0};
  const std::int64_t blast_start = link::steady_now_ns();
  std::thread blast([&] {
    constexpr int kBurst = 32;
    auto pause = std::chrono::microseconds(300);
    std::uint64_t drops_seen = socket_before.drops;
    int sent = 0;
    while (sent < kForeignDatagrams) {
      for (int i = 0; i < kBurst && sent < kForeignDatagrams; ++i) {
        const Bytes d = foreign.next();
        if (::sendto(blaster, d.data(), d.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to) ==
            static_cast<ssize_t>(d.size())) {
          ++sent;
        }
      }
      foreign_sent = sent;
      if ((sent / kBurst) % 16 == 0) {
        const std::uint64_t drops = udp_socket(port).drops;
        if (drops > drops_seen) {
          pause = std::min(pause * 2, std::chrono::microseconds(20'000));
        } else {
          pause = std::max(pause * 9 / 10, std::chrono::microseconds(100));
        }
        drops_seen = drops;
      }
      std::this_thread::sleep_for(pause);
    }
    blasting = false;
  });

  // Meanwhile: replays and garbage from the ground station's own address, and the watch.
  Mutator local(key.value(), captured, 777);
  int from_gs = 0;
  std::uint64_t peak_rss = resident_bytes(agent.pid());
  int samples = 0, not_alive = 0, not_confirmed = 0;
  float min_hb_rate = 1e9f;
  while (blasting || from_gs < kFromGroundStation) {
    if (from_gs < kFromGroundStation) {
      std::vector<Bytes> burst;
      for (int i = 0; i < 50; ++i) {
        // Half replays, half anything else (the agent counts these against the ground station).
        burst.push_back(i % 2 ? local.make(Mutator::replayed) : local.next());
      }
      from_gs += static_cast<int>(burst.size());
      gs.inject(std::move(burst));
    }
    peak_rss = std::max(peak_rss, resident_bytes(agent.pid()));
    const auto a = gs.agent();
    ++samples;
    not_alive += !(a && a->alive);
    not_confirmed += !(a && a->confirmed);
    if (a) min_hb_rate = std::min(min_hb_rate, a->stats.rate_hz[1]);
    std::this_thread::sleep_for(25ms);
  }
  blast.join();
  const std::int64_t blast_end = link::steady_now_ns();

  // Let the socket drain and the counters reach a health message.
  for (int i = 0; i < 200 && udp_socket(port).rx_queue > 0; ++i) std::this_thread::sleep_for(10ms);
  std::this_thread::sleep_for(600ms);
  peak_rss = std::max(peak_rss, resident_bytes(agent.pid()));
  const auto after = gs.last_health();
  ASSERT_TRUE(after.has_value());
  const std::string gs_is =
      "ground_station 127.0.0.1:" + std::to_string(gs.local_endpoint().port());
  const auto health = gs.health();

  // Nothing came back to the blaster: the agent never took it for a peer.
  int answered = 0;
  std::uint8_t sink[2048];
  while (::recv(blaster, sink, sizeof sink, MSG_DONTWAIT) >= 0) ++answered;
  ::close(blaster);

  // The ground station goes quiet before the agent stops, so every datagram sent is accounted for.
  gs.stop();
  const std::uint64_t gs_sent = gs.sent_count();
  std::this_thread::sleep_for(100ms);
  const SocketCounters socket_after = udp_socket(port);
  agent.send_signal(SIGTERM);
  ASSERT_EQ(agent.wait_exit(3s), 0) << agent.stderr_text();
  const std::string log = agent.stderr_text();
  const Summary summary = parse_summary(log);
  ASSERT_TRUE(summary.complete) << log;

  // Health kept coming, with no gap, and the agent kept hearing our heartbeats.
  std::int64_t max_gap_ns = 0, last = blast_start;
  std::uint64_t max_rss_reported = 0;
  float max_since_heard_ms = 0;
  int during = 0;
  for (const HealthSample& s : health) {
    if (s.arrived_ns < blast_start) continue;
    max_gap_ns = std::max(max_gap_ns, s.arrived_ns - last);
    last = s.arrived_ns;
    max_rss_reported = std::max(max_rss_reported, s.health.rss_bytes);
    max_since_heard_ms = std::max(max_since_heard_ms, s.health.link.since_heard_ms);
    during += s.arrived_ns <= blast_end;
  }
  const double blast_s = static_cast<double>(blast_end - blast_start) / 1e9;

  const std::uint64_t drops = socket_after.drops - socket_before.drops;
  std::uint64_t counted = summary.unknown_rejected + summary.unknown_duplicated;
  std::uint64_t other_peers = 0;
  for (const auto& p : summary.peers) {
    counted += p.received + p.duplicated + p.rejected;
    if (p.who != gs_is) other_peers += p.received + p.duplicated + p.rejected;
  }
  const std::uint64_t gs_rejections = (after->link.rejected - before->link.rejected) +
                                      (after->link.duplicated - before->link.duplicated);
  const auto log_lines = lines_of(log);
  const int applied_lines =
      static_cast<int>(std::count_if(log_lines.begin(), log_lines.end(), [](const std::string& l) {
        return l.find("applied command") != std::string::npos;
      }));

  const auto ull = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
  std::printf(
      "[ figures  ] sent %d from a foreign socket + %d from the ground station's in %.2f s"
      " (%.0f/s); kernel drops %llu\n",
      foreign_sent.load(), from_gs, blast_s, (foreign_sent + from_gs) / blast_s, ull(drops));
  for (const auto& [k, n] : foreign.made()) {
    std::printf("[ figures  ]   foreign %-20s %6d\n", Mutator::name(k), n);
  }
  std::printf(
      "[ figures  ] agent socket received %llu; link counted %llu: unknown sources "
      "rejected %llu + duplicated %llu, peers other than ours %llu\n",
      ull(summary.socket_received), ull(counted), ull(summary.unknown_rejected),
      ull(summary.unknown_duplicated), ull(other_peers));
  for (const auto& [r, n] : summary.unknown_by_reason) {
    std::printf("[ figures  ]   unknown %-18s %6llu\n", r.c_str(), ull(n));
  }
  std::printf(
      "[ figures  ] AgentHealth.link (from our address): rejected %llu -> %llu, "
      "duplicated %llu -> %llu\n",
      ull(before->link.rejected), ull(after->link.rejected), ull(before->link.duplicated),
      ull(after->link.duplicated));
  for (const ReasonCount& r : after->link.rejected_by_reason) {
    std::printf("[ figures  ]   ours %-18s %6u\n", to_string(static_cast<DropReason>(r.reason)),
                r.count);
  }
  std::printf(
      "[ figures  ] peak VmRSS %.1f MB, peak AgentHealth.rss_bytes %.1f MB; health "
      "during the blast %d (%.1f/s), longest gap %.0f ms; agent since_heard_ms max %.0f; "
      "lowest heartbeat rate seen %.1f/s; datagrams back to the blaster %d\n",
      peak_rss / 1048576.0, max_rss_reported / 1048576.0, during, during / blast_s,
      max_gap_ns / 1e6, max_since_heard_ms, min_hb_rate, answered);

  // The volume: the bar's 100,000 and more, and most of it reached the agent.
  EXPECT_EQ(foreign_sent, kForeignDatagrams);
  EXPECT_GE(from_gs, kFromGroundStation);
  EXPECT_LE(drops, static_cast<std::uint64_t>(foreign_sent + from_gs) / 10);
  // Every datagram is accounted for: what the socket got is what was sent less kernel drops, and
  // the link counted each one it got.
  EXPECT_EQ(summary.socket_received + drops, static_cast<std::uint64_t>(foreign_sent) + gs_sent);
  EXPECT_EQ(counted, summary.socket_received);
  EXPECT_GE(summary.unknown_rejected + summary.unknown_duplicated,
            static_cast<std::uint64_t>(foreign_sent) * 9 / 10);
  // Each kind of bad datagram met its own reason.
  for (const char* reason : {"too_short", "too_large", "bad_magic", "bad_version", "bad_length",
                             "bad_tag", "unknown_type", "malformed_payload", "wrong_role"}) {
    EXPECT_GT(summary.unknown_by_reason.count(reason) ? summary.unknown_by_reason.at(reason) : 0,
              0u)
        << reason;
  }
  // What came from the ground station's address was dropped and counted against it.
  EXPECT_GE(gs_rejections, static_cast<std::uint64_t>(from_gs) * 9 / 10);
  EXPECT_LE(gs_rejections, static_cast<std::uint64_t>(from_gs));

  // The link held: alive and confirmed at every look, health with no gap of 2 s, heartbeats heard
  // both ways all along.
  EXPECT_GT(samples, 10);
  EXPECT_EQ(not_alive, 0);
  EXPECT_EQ(not_confirmed, 0);
  EXPECT_LT(max_gap_ns, 2'000'000'000);
  EXPECT_GE(during / blast_s, 5.0);
  EXPECT_GE(min_hb_rate, 1.f);
  EXPECT_GE(max_since_heard_ms, 0.f);
  EXPECT_LT(max_since_heard_ms, 2000.f);

  // Nothing acted on: the command applied before the blast is still the only one, and the agent
  // never answered the blaster (so never took it for a peer).
  EXPECT_EQ(after->commands_applied, 1u);
  EXPECT_EQ(applied_lines, 1);
  EXPECT_EQ(answered, 0);
  EXPECT_EQ(other_peers, 0u) << "the agent accepted datagrams from the blaster's address";

  // Memory.
  EXPECT_LT(peak_rss, kRssLimit);
  EXPECT_LT(max_rss_reported, kRssLimit);
}

}  // namespace
