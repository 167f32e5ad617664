// The real vireo-agent process: key files at start, --gen-key, the link over loopback UDP with a
// test ground station, health telemetry rates, commands, and shutdown on signals.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "agent/agent_process.h"
#include "agent/ground_station.h"
#include "agent/live_agent.h"
#include "protocol/auth.h"
#include "protocol/codec.h"

namespace {

using namespace std::chrono_literals;
using namespace vireo;
using namespace vireo::testing;
using protocol::AckResult;
using protocol::CommandKind;
using protocol::CommandOutcome;

const std::string kValidKeyHex(64, 'a');

long newlines(const std::string& s) {
  return std::count(s.begin(), s.end(), '\n');
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

unsigned mode_of(const std::filesystem::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return 0xFFFF;
  return static_cast<unsigned>(st.st_mode & 07777);
}

// A key-file failure at start: non-zero exit within 2 s, nothing on stdout, one line on stderr
// that names the file and contains `reason`.
void expect_key_rejected(const RunResult& r, const std::filesystem::path& file,
                         const std::string& reason) {
  ASSERT_TRUE(r.exit_code.has_value()) << "still running after 5 s; stderr: " << r.err;
  EXPECT_NE(*r.exit_code, 0);
  EXPECT_LT(r.elapsed.count(), 2000);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(newlines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(file.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("listening"), std::string::npos) << r.err;
}

TEST(VireoAgent, MissingKeyFileStopsItAtStart) {
  TempDir dir;
  const auto key = dir / "absent.key";
  expect_key_rejected(run_agent({"--key", key.string(), "--listen", "127.0.0.1:0"}), key,
                      "No such file or directory");
}

TEST(VireoAgent, UnreadableKeyFileStopsItAtStart) {
  TempDir dir;
  const auto key = dir / "unreadable.key";
  write_file(key, kValidKeyHex + "\n", 0000);
  // As root the file would be readable anyway: the child runs without the capabilities that
  // override file permissions.
  const auto r = run_agent({"--key", key.string(), "--listen", "127.0.0.1:0"}, 5s,
                           SpawnOptions{.umask = std::nullopt,
                                        .drop_file_capabilities = true,
                                        .file_size_limit_bytes = std::nullopt});
  if (r.exit_code == 126) GTEST_SKIP() << "cannot drop CAP_DAC_OVERRIDE here: " << r.err;
  expect_key_rejected(r, key, "cannot be read: Permission denied");
}

TEST(VireoAgent, WrongLengthKeyFileStopsItAtStart) {
  TempDir dir;
  const auto short_key = dir / "short.key";
  write_file(short_key, std::string(63, 'a') + "\n", 0600);
  expect_key_rejected(run_agent({"--key", short_key.string(), "--listen", "127.0.0.1:0"}),
                      short_key, "expected 64 hex characters (32 bytes), found 63");
  const auto long_key = dir / "long.key";
  write_file(long_key, std::string(66, 'a'), 0600);
  expect_key_rejected(run_agent({"--key", long_key.string(), "--listen", "127.0.0.1:0"}), long_key,
                      "found 66");
  const auto empty_key = dir / "empty.key";
  write_file(empty_key, "", 0600);
  expect_key_rejected(run_agent({"--key", empty_key.string(), "--listen", "127.0.0.1:0"}),
                      empty_key, "found 0");
  const auto not_hex = dir / "nothex.key";
  write_file(not_hex, std::string(63, 'a') + "g", 0600);
  expect_key_rejected(run_agent({"--key", not_hex.string(), "--listen", "127.0.0.1:0"}), not_hex,
                      "character 64 is not a hex digit");
}

TEST(VireoAgent, KeyFileReadableByOthersStopsItAtStart) {
  TempDir dir;
  const auto key = dir / "open.key";
  write_file(key, kValidKeyHex + "\n", 0644);
  expect_key_rejected(run_agent({"--key", key.string(), "--listen", "127.0.0.1:0"}), key,
                      "mode 0644");
}

TEST(VireoAgent, KeyPathThatIsADirectoryStopsItAtStart) {
  TempDir dir;
  expect_key_rejected(run_agent({"--key", dir.path().string(), "--listen", "127.0.0.1:0"}),
                      dir.path(), "not a regular file");
}

TEST(VireoAgent, GenKeyWritesMode0600AndRefusesToOverwrite) {
  TempDir dir;
  const auto key = dir / "new.key";
  // umask 0: the mode must not depend on the caller's mask.
  const auto first = run_agent(
      {"--gen-key", key.string()}, 5s,
      SpawnOptions{
          .umask = 0u, .drop_file_capabilities = false, .file_size_limit_bytes = std::nullopt});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(mode_of(key), 0600u);
  const std::string text = read_text(key);
  EXPECT_EQ(text.size(), 65u);  // 64 hex characters and a newline
  EXPECT_TRUE(protocol::load_key_file(key).ok());
  EXPECT_NE(first.out.find(key.string()), std::string::npos) << first.out;

  const auto second = run_agent({"--gen-key", key.string()});
  ASSERT_TRUE(second.exit_code.has_value());
  EXPECT_NE(*second.exit_code, 0);
  EXPECT_EQ(newlines(second.err), 1) << second.err;
  EXPECT_NE(second.err.find(key.string()), std::string::npos) << second.err;
  EXPECT_NE(second.err.find("File exists"), std::string::npos) << second.err;
  EXPECT_EQ(read_text(key), text);  // untouched
  EXPECT_EQ(mode_of(key), 0600u);

  // Two fresh keys differ.
  const auto other = dir / "other.key";
  ASSERT_EQ(run_agent({"--gen-key", other.string()}).exit_code, 0);
  EXPECT_NE(read_text(other), text);
}

TEST(VireoAgent, BadCommandLineIsOneLineAndExitCode2) {
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"--bogus"},
                                             {"--no-link", "--health-rate", "500"},
                                             {"--no-link", "--vehicle-id", "0"},
                                             {}}) {
    const auto r = run_agent(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(newlines(r.err), 1) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

TEST(VireoAgent, VersionAndHelpGoToStdoutWithExitCode0) {
  const auto version = run_agent({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("vireo-agent ", 0), 0u) << version.out;
  EXPECT_EQ(newlines(version.out), 1);
  const auto help = run_agent({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--key"), std::string::npos);
  EXPECT_EQ(help.err, "");
}

TEST_F(LiveAgent, GroundStationBecomesAliveAndConfirmed) {
  start({"--vehicle-id", "42"});
  ASSERT_TRUE(gs_->wait_connected(3s)) << agent_->stderr_text();
  const auto a = gs_->agent();
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->role, protocol::Role::agent);
  EXPECT_EQ(a->vehicle_id, 42);
  EXPECT_NE(a->session_id, 0u);
  // The agent's log names the session the ground station sees, and says it connected.
  EXPECT_TRUE(agent_->wait_for_stderr("session " + std::to_string(a->session_id), 1s));
  EXPECT_TRUE(agent_->wait_for_stderr("ground_station 127.0.0.1:", 2s)) << agent_->stderr_text();
  // Both ends measure the round trip from heartbeat echoes.
  std::this_thread::sleep_for(1200ms);
  const auto later = gs_->agent();
  ASSERT_TRUE(later.has_value());
  EXPECT_GE(later->stats.counters.rtt_ms, 0.f);
  EXPECT_LT(later->stats.counters.rtt_ms, 100.f);
  EXPECT_EQ(later->stats.counters.rejected, 0u);
  const auto h = gs_->last_health();
  ASSERT_TRUE(h.has_value());
  EXPECT_GE(h->link.rtt_ms, 0.f);
  EXPECT_EQ(h->link.rejected, 0u);
  EXPECT_GT(h->rss_bytes, 0u);
  EXPECT_GT(h->uptime_ms, 0u);
  ASSERT_FALSE(h->loops.empty());
  EXPECT_EQ(h->loops[0].name, "health");
}

TEST_F(LiveAgent, HealthArrivesAt10HzAndFollowsSetHealthRate) {
  start();
  ASSERT_TRUE(gs_->wait_connected(3s)) << agent_->stderr_text();
  std::this_thread::sleep_for(300ms);  // settle: the agent learns the peer on a 50 ms tick
  const double at_10 = health_rate(2s);
  EXPECT_GE(at_10, 8.0);
  EXPECT_LE(at_10, 12.0);
  auto h = gs_->last_health();
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->health_rate_hz, 10.f);
  EXPECT_EQ(h->commands_applied, 0u);

  const auto applied = gs_->command(CommandKind::set_health_rate,
                                    protocol::encode_struct(protocol::SetHealthRate{20}), 3s);
  ASSERT_TRUE(applied.has_value());
  EXPECT_EQ(applied->status, CommandOutcome::Status::applied) << applied->reason;
  EXPECT_EQ(applied->reason, "");
  std::this_thread::sleep_for(300ms);
  const double at_20 = health_rate(2s);
  EXPECT_GE(at_20, 16.0);
  EXPECT_LE(at_20, 24.0);
  h = gs_->last_health();
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->health_rate_hz, 20.f);
  EXPECT_EQ(h->commands_applied, 1u);

  const auto rejected = gs_->command(CommandKind::set_health_rate,
                                     protocol::encode_struct(protocol::SetHealthRate{500}), 3s);
  ASSERT_TRUE(rejected.has_value());
  EXPECT_EQ(rejected->status, CommandOutcome::Status::rejected);
  EXPECT_NE(rejected->reason.find("500"), std::string::npos) << rejected->reason;
  EXPECT_NE(rejected->reason.find("outside 1..50"), std::string::npos) << rejected->reason;
  std::this_thread::sleep_for(300ms);
  h = gs_->last_health();
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->health_rate_hz, 20.f);
  EXPECT_EQ(h->commands_applied, 1u);
  const double still_20 = health_rate(1s);
  EXPECT_GE(still_20, 16.0);
  EXPECT_LE(still_20, 24.0);
}

TEST_F(LiveAgent, MalformedCommandBodyIsRejectedWithAReason) {
  start();
  ASSERT_TRUE(gs_->wait_connected(3s)) << agent_->stderr_text();
  const auto bad_body = gs_->command(CommandKind::set_health_rate, {1, 2}, 3s);
  ASSERT_TRUE(bad_body.has_value());
  EXPECT_EQ(bad_body->status, CommandOutcome::Status::rejected);
  EXPECT_EQ(bad_body->reason, "set_health_rate: malformed body");
  const auto extra_body = gs_->command(CommandKind::reset_link_stats, {0}, 3s);
  ASSERT_TRUE(extra_body.has_value());
  EXPECT_EQ(extra_body->status, CommandOutcome::Status::rejected);
  EXPECT_EQ(extra_body->reason, "reset_link_stats: takes no body");
  const auto reset = gs_->command(CommandKind::reset_link_stats, {}, 3s);
  ASSERT_TRUE(reset.has_value());
  EXPECT_EQ(reset->status, CommandOutcome::Status::applied) << reset->reason;
}

// A captured command, sent again byte for byte: from the ground station's own address, and from
// another address (an attacker on the path needs no key for this). Neither copy may be applied,
// and the agent must not start talking to the other address.
TEST_F(LiveAgent, ReplayedCommandIsNotAppliedFromAnyAddress) {
  start();
  ASSERT_TRUE(gs_->wait_connected(3s)) << agent_->stderr_text();
  const auto applied = gs_->command(CommandKind::set_health_rate,
                                    protocol::encode_struct(protocol::SetHealthRate{12}), 3s);
  ASSERT_TRUE(applied.has_value());
  ASSERT_EQ(applied->status, CommandOutcome::Status::applied);
  std::vector<std::vector<std::uint8_t>> commands;
  for (const auto& d : gs_->sent()) {
    if (d.size() > 3 && d[3] == static_cast<std::uint8_t>(protocol::MessageType::command)) {
      commands.push_back(d);
    }
  }
  ASSERT_FALSE(commands.empty());

  gs_->inject(commands);  // same address: the replay window knows these

  boost::asio::io_context io;
  boost::asio::ip::udp::socket other(io, {boost::asio::ip::make_address("127.0.0.1"), 0});
  const link::Endpoint agent_at(boost::asio::ip::make_address("127.0.0.1"), port_);
  for (int copy = 0; copy < 3; ++copy) {
    for (const auto& d : commands) other.send_to(boost::asio::buffer(d), agent_at);
  }
  std::this_thread::sleep_for(700ms);

  const auto h = gs_->last_health();
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->commands_applied, 1u);
  EXPECT_EQ(h->health_rate_hz, 12.f);
  EXPECT_GE(h->link.duplicated, commands.size());  // counted against the ground station
  const std::string err = agent_->stderr_text();
  std::size_t applied_lines = 0;
  for (const auto& line : lines_of(err))
    applied_lines += line.find("applied command") != std::string::npos;
  EXPECT_EQ(applied_lines, 1u) << err;
  other.non_blocking(true);
  std::array<std::uint8_t, 2048> reply{};
  link::Endpoint from;
  boost::system::error_code ec;
  std::size_t answers = 0;
  while (other.receive_from(boost::asio::buffer(reply), from, 0, ec), !ec) ++answers;
  EXPECT_EQ(answers, 0u) << "the agent answered an address that only replayed old datagrams";
}

// SIGTERM and SIGINT: exit code 0 within 1 s, with a "stopping" line and the link summary.
void expect_clean_stop(AgentProcess& agent, int signal, const std::string& name) {
  const auto sent = std::chrono::steady_clock::now();
  agent.send_signal(signal);
  const auto code = agent.wait_exit(5s);
  const auto took = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::steady_clock::now() - sent);
  ASSERT_TRUE(code.has_value()) << "did not stop within 5 s";
  EXPECT_EQ(*code, 0) << agent.stderr_text();
  EXPECT_LT(took.count(), 1000);
  const std::string err = agent.stderr_text();
  EXPECT_NE(err.find("stopping on " + name), std::string::npos) << err;
  EXPECT_NE(err.find("unknown sources: rejected"), std::string::npos) << err;
  EXPECT_NE(err.find("] stopped"), std::string::npos) << err;
}

TEST_F(LiveAgent, SigtermStopsItCleanlyWithinOneSecond) {
  start();
  ASSERT_TRUE(gs_->wait_connected(3s));
  expect_clean_stop(*agent_, SIGTERM, "SIGTERM");
  // The summary names the ground station it talked to.
  EXPECT_NE(agent_->stderr_text().find("peer ground_station 127.0.0.1:"), std::string::npos);
}

TEST_F(LiveAgent, SigintStopsItCleanlyWithinOneSecond) {
  start();
  ASSERT_TRUE(gs_->wait_connected(3s));
  expect_clean_stop(*agent_, SIGINT, "SIGINT");
}

TEST(VireoAgent, DurationStopsItWithExitCode0) {
  const auto r = run_agent({"--no-link", "--duration", "0.3"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GE(r.elapsed.count(), 300);
  EXPECT_LT(r.elapsed.count(), 2000);
  EXPECT_NE(r.err.find("duration reached"), std::string::npos) << r.err;
}

TEST(VireoAgent, PortInUseIsOneClearLine) {
  TempDir dir;
  ASSERT_TRUE(protocol::generate_key_file(dir / "k").ok());
  AgentProcess first({"--key", (dir / "k").string(), "--listen", "127.0.0.1:0"});
  const std::uint16_t port = first.wait_for_port();
  ASSERT_NE(port, 0);
  const auto second =
      run_agent({"--key", (dir / "k").string(), "--listen", "127.0.0.1:" + std::to_string(port)});
  ASSERT_TRUE(second.exit_code.has_value());
  EXPECT_NE(*second.exit_code, 0);
  EXPECT_EQ(newlines(second.err), 1) << second.err;
  EXPECT_NE(second.err.find("cannot listen on 127.0.0.1:" + std::to_string(port)),
            std::string::npos)
      << second.err;
}

}  // namespace
