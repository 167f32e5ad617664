// Command delivery: the sender's retry schedule and the receiver's at-most-once ledger.

#include <gtest/gtest.h>

#include <map>

#include "protocol/commands.h"

namespace vireo::protocol {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// Calls due() every millisecond from `start` to `end` and records when each copy went out.
std::map<std::uint32_t, std::vector<std::int64_t>> copies_over(CommandSender& s, std::int64_t start,
                                                               std::int64_t end) {
  std::map<std::uint32_t, std::vector<std::int64_t>> sent;
  for (std::int64_t t = start; t <= end; t += kMs) {
    for (const Command& c : s.due(t)) sent[c.command_id].push_back(t / kMs);
  }
  return sent;
}

TEST(CommandSender, RetriesWithExponentialBackoffThenGivesUp) {
  CommandSender s;  // 200 ms, doubling, capped at 2 s, 8 attempts
  Command c;
  c.kind = CommandKind::reset_link_stats;
  const auto id = s.submit(c, 0);
  EXPECT_NE(id, 0u);
  EXPECT_EQ(s.pending(), 1u);
  const auto sent = copies_over(s, 0, 20'000 * kMs);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent.at(id), (std::vector<std::int64_t>{0, 200, 600, 1400, 3000, 5000, 7000, 9000}));
  EXPECT_EQ(s.pending(), 0u);
  const auto out = s.take_timed_out();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].command_id, id);
  EXPECT_EQ(out[0].kind, CommandKind::reset_link_stats);
  EXPECT_EQ(out[0].status, CommandOutcome::Status::timed_out);
  EXPECT_EQ(out[0].attempts, 8);
  EXPECT_FALSE(out[0].reason.empty());
  EXPECT_TRUE(s.take_timed_out().empty()) << "an outcome is handed out once";
}

TEST(CommandSender, GivesUpOneTimeoutAfterTheLastAttempt) {
  CommandSender s({100 * kMs, 1.5, 400 * kMs, 4});
  const auto id = s.submit(Command{}, 1000 * kMs);
  // 1000, +100, +150, +225; the 4th wait is 337.5 ms after the last copy.
  const auto sent = copies_over(s, 1000 * kMs, 1812 * kMs);
  EXPECT_EQ(sent.at(id), (std::vector<std::int64_t>{1000, 1100, 1250, 1475}));
  EXPECT_EQ(s.pending(), 1u) << "1812 ms is still before 1475 + 337.5";
  EXPECT_TRUE(s.due(1813 * kMs).empty());
  EXPECT_EQ(s.pending(), 0u);
  EXPECT_EQ(s.take_timed_out().size(), 1u);
}

TEST(CommandSender, AckIsMatchedOnce) {
  CommandSender s;
  const auto a = s.submit(Command{}, 0);
  Command rate;
  rate.kind = CommandKind::set_health_rate;
  const auto b = s.submit(rate, 0);
  const auto c = s.submit(Command{}, 0);
  EXPECT_LT(a, b);
  EXPECT_LT(b, c);
  EXPECT_EQ(s.due(0).size(), 3u);

  auto o = s.on_ack({b, AckResult::applied, ""});
  ASSERT_TRUE(o);
  EXPECT_EQ(o->command_id, b);
  EXPECT_EQ(o->kind, CommandKind::set_health_rate);
  EXPECT_EQ(o->status, CommandOutcome::Status::applied);
  EXPECT_EQ(o->attempts, 1);
  EXPECT_FALSE(s.on_ack({b, AckResult::applied, ""})) << "second ack of the same command";
  EXPECT_FALSE(s.on_ack({9999, AckResult::applied, ""})) << "ack of a command never sent";
  EXPECT_EQ(s.pending(), 2u);

  // b is no longer retried; a and c are.
  const auto retries = s.due(200 * kMs);
  ASSERT_EQ(retries.size(), 2u);
  EXPECT_EQ(retries[0].command_id, a);
  EXPECT_EQ(retries[1].command_id, c);

  auto r = s.on_ack({c, AckResult::rejected, "no such mode"});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, CommandOutcome::Status::rejected);
  EXPECT_EQ(r->reason, "no such mode");
  EXPECT_EQ(r->attempts, 2);
  EXPECT_EQ(s.pending(), 1u);
}

TEST(CommandSender, AckAfterGivingUpIsIgnored) {
  CommandSender s({10 * kMs, 2, 10 * kMs, 1});
  const auto id = s.submit(Command{}, 0);
  s.due(0);
  s.due(10 * kMs);
  ASSERT_EQ(s.take_timed_out().size(), 1u);
  EXPECT_FALSE(s.on_ack({id, AckResult::applied, ""}));
}

TEST(CommandSender, AbandonReportsEverythingInFlight) {
  CommandSender s;
  const auto a = s.submit(Command{}, 0);
  const auto b = s.submit(Command{}, 0);
  s.due(0);
  const auto out = s.abandon("agent restarted");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].command_id, a);
  EXPECT_EQ(out[1].command_id, b);
  for (const auto& o : out) {
    EXPECT_EQ(o.status, CommandOutcome::Status::timed_out);
    EXPECT_EQ(o.reason, "agent restarted");
    EXPECT_EQ(o.attempts, 1);
  }
  EXPECT_EQ(s.pending(), 0u);
  EXPECT_TRUE(s.due(10'000 * kMs).empty());
}

TEST(CommandLedger, AppliesEachIdOnceAndRepeatsTheStoredAck) {
  CommandLedger ledger;
  std::map<std::uint32_t, int> calls;
  auto apply = [&](const Command& c) -> std::string {
    ++calls[c.command_id];
    return c.kind == CommandKind::reset_link_stats ? "" : "rate out of range";
  };
  Command ok{1, 5, CommandKind::reset_link_stats, {}};
  Command no{2, 5, CommandKind::set_health_rate, {}};
  for (int copy = 0; copy < 5; ++copy) {
    const CommandAck a = ledger.handle(ok, apply);
    EXPECT_EQ(a.command_id, 1u);
    EXPECT_EQ(a.result, AckResult::applied);
    EXPECT_EQ(a.reason, "");
    const CommandAck b = ledger.handle(no, apply);
    EXPECT_EQ(b.command_id, 2u);
    EXPECT_EQ(b.result, AckResult::rejected);
    EXPECT_EQ(b.reason, "rate out of range");
  }
  EXPECT_EQ(calls[1], 1);
  EXPECT_EQ(calls[2], 1);
  EXPECT_EQ(ledger.applied(), 1u);
  EXPECT_EQ(ledger.repeats(), 8u);
  // A repeat carrying a different body is still the same command id: not applied again.
  Command changed = ok;
  changed.kind = CommandKind::set_health_rate;
  EXPECT_EQ(ledger.handle(changed, apply).result, AckResult::applied);
  EXPECT_EQ(calls[1], 1);
}

TEST(CommandLedger, LongReasonsAreCutToTheAckBound) {
  CommandLedger ledger;
  const auto ack = ledger.handle(Command{3, 0, CommandKind::set_health_rate, {}},
                                 [](const Command&) { return std::string(1000, 'r'); });
  EXPECT_EQ(ack.result, AckResult::rejected);
  EXPECT_EQ(ack.reason.size(), 200u);
}

TEST(CommandLedger, RemembersTheLastCapacityIds) {
  CommandLedger ledger(4);
  int calls = 0;
  auto apply = [&](const Command&) {
    ++calls;
    return std::string();
  };
  for (std::uint32_t id = 1; id <= 6; ++id) ledger.handle(Command{id, 0, {}, {}}, apply);
  EXPECT_EQ(calls, 6);
  for (std::uint32_t id = 3; id <= 6; ++id) ledger.handle(Command{id, 0, {}, {}}, apply);
  EXPECT_EQ(calls, 6) << "the last four are remembered";
  ledger.handle(Command{1, 0, {}, {}}, apply);
  EXPECT_EQ(calls, 7) << "the oldest were forgotten";
}

TEST(CommandLedger, ZeroCapacityRemembersNothingAndDoesNotCrash) {
  CommandLedger ledger(0);
  int calls = 0;
  auto apply = [&](const Command&) {
    ++calls;
    return std::string();
  };
  ledger.handle(Command{1, 0, {}, {}}, apply);
  ledger.handle(Command{1, 0, {}, {}}, apply);
  EXPECT_EQ(calls, 2);
}

TEST(CommandLedger, ClearForgetsIds) {
  CommandLedger ledger;
  int calls = 0;
  auto apply = [&](const Command&) {
    ++calls;
    return std::string();
  };
  ledger.handle(Command{1, 0, {}, {}}, apply);
  ledger.clear();
  ledger.handle(Command{1, 0, {}, {}}, apply);
  EXPECT_EQ(calls, 2);
}

}  // namespace
}  // namespace vireo::protocol
