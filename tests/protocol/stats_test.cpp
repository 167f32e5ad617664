// Receive-side link statistics, fed the way the Link feeds them.

#include <gtest/gtest.h>

#include <random>

#include "protocol/replay.h"
#include "protocol/stats.h"

namespace vireo::protocol {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kS = 1000 * kMs;

// A ReplayWindow and LinkStats wired as in Link::receive.
struct Receiver {
  ReplayWindow window;
  LinkStats stats;
  SeqVerdict take(std::uint32_t session, std::uint32_t seq, std::int64_t now,
                  MessageType type = MessageType::heartbeat, std::size_t bytes = 100) {
    const SeqVerdict v = window.check_and_mark(session, seq, now);
    if (v == SeqVerdict::duplicate) {
      stats.on_rejected(DropReason::duplicate, now);
    } else if (v == SeqVerdict::too_old) {
      stats.on_rejected(DropReason::replayed, now);
    } else {
      stats.on_accepted(type, v, bytes, now);
      stats.set_missing(window.missing());
    }
    return v;
  }
};

TEST(LinkStats, StartsEmpty) {
  LinkStats s;
  const auto snap = s.snapshot(5 * kS);
  EXPECT_EQ(snap.counters.received, 0u);
  EXPECT_EQ(snap.counters.lost, 0u);
  EXPECT_EQ(snap.counters.loss_pct, 0.f);
  EXPECT_EQ(snap.counters.rtt_ms, -1.f);
  EXPECT_EQ(snap.counters.since_heard_ms, -1.f);
  EXPECT_TRUE(snap.counters.rejected_by_reason.empty());
  EXPECT_EQ(snap.sessions_seen, 0u);
}

TEST(LinkStats, CountsReceivedLostDuplicatedReorderedRejected) {
  Receiver r;
  std::int64_t t = 0;
  for (std::uint32_t seq = 1; seq <= 100; ++seq) {
    if (seq % 10 == 5) continue;  // 10 lost: 5, 15, ..., 95
    r.take(7, seq, t += kMs);
  }
  r.take(7, 96, t += kMs);  // duplicate
  r.take(7, 97, t += kMs);  // duplicate
  r.stats.on_rejected(DropReason::bad_tag, t);
  r.stats.on_rejected(DropReason::bad_tag, t);
  r.stats.on_rejected(DropReason::malformed_payload, t);
  auto c = r.stats.snapshot(t).counters;
  EXPECT_EQ(c.received, 90u);
  EXPECT_EQ(c.lost, 10u);
  EXPECT_EQ(c.duplicated, 2u);
  EXPECT_EQ(c.reordered, 0u);
  EXPECT_EQ(c.rejected, 3u);
  ASSERT_EQ(c.rejected_by_reason.size(), 2u);
  EXPECT_EQ(c.rejected_by_reason[0].reason, static_cast<std::uint8_t>(DropReason::bad_tag));
  EXPECT_EQ(c.rejected_by_reason[0].count, 2u);
  EXPECT_EQ(c.rejected_by_reason[1].reason,
            static_cast<std::uint8_t>(DropReason::malformed_payload));
  EXPECT_EQ(c.rejected_by_reason[1].count, 1u);
  // Loss counts from the first datagram: 10 lost against 89 received after it.
  EXPECT_NEAR(c.loss_pct, 10.f, 0.2f);

  // Two of the lost ones arrive late: reordered, and no longer lost.
  r.take(7, 95, t += kMs);
  r.take(7, 85, t += kMs);
  c = r.stats.snapshot(t).counters;
  EXPECT_EQ(c.received, 92u);
  EXPECT_EQ(c.reordered, 2u);
  EXPECT_EQ(c.lost, 8u);
  EXPECT_NEAR(c.loss_pct, 8.f, 0.2f);
  EXPECT_EQ(r.stats.snapshot(t).rejected_by_reason[static_cast<int>(DropReason::bad_tag)], 2u);
}

TEST(LinkStats, LossPercentStaysInRangeWhenLatePacketsFillGapsCountedEarlier) {
  Receiver r;
  // The loss window starts at a mark taken while 2 and 3 were missing; they then arrive late, so
  // the link lost fewer packets than it had when the window began.
  r.take(1, 1, 0);
  r.take(1, 4, 100 * kMs);    // 2 and 3 missing
  r.take(1, 5, 1000 * kMs);   // a mark with 2 lost
  r.take(1, 6, 10500 * kMs);  // the t=0 mark leaves the 10 s window; the 2-lost one is first
  r.take(1, 2, 10600 * kMs);  // late
  r.take(1, 3, 10700 * kMs);  // late
  const auto c = r.stats.snapshot(10700 * kMs).counters;
  EXPECT_EQ(c.lost, 0u);
  EXPECT_GE(c.loss_pct, 0.f);
  EXPECT_LE(c.loss_pct, 100.f);
  EXPECT_FLOAT_EQ(c.loss_pct, 0.f);
}

TEST(LinkStats, LossPercentUnderRandomLossAndReordering) {
  std::mt19937_64 rng(4);
  Receiver r;
  std::int64_t t = 0;
  std::uint32_t held = 0;
  int sent = 0, lost = 0;
  for (std::uint32_t seq = 1; seq <= 20000; ++seq) {
    t += 500'000;  // 2000 datagrams per second
    ++sent;
    if (rng() % 100 < 15) {
      ++lost;
      continue;
    }
    if (!held && rng() % 10 == 0) {
      held = seq;
      continue;
    }
    r.take(9, seq, t);
    if (held) {
      r.take(9, held, t);
      held = 0;
    }
    const auto c = r.stats.snapshot(t).counters;
    ASSERT_GE(c.loss_pct, 0.f) << seq;
    ASSERT_LE(c.loss_pct, 100.f) << seq;
  }
  const auto c = r.stats.snapshot(t).counters;
  EXPECT_EQ(c.lost, static_cast<std::uint64_t>(lost + (held ? 1 : 0)));
  EXPECT_EQ(c.received, static_cast<std::uint64_t>(sent - lost - (held ? 1 : 0)));
  EXPECT_NEAR(c.loss_pct, 15.f, 1.5f);  // over the last 10 s = 20,000 datagrams
}

TEST(LinkStats, LossPercentForgetsLossOlderThanTenSeconds) {
  Receiver r;
  std::uint32_t seq = 0;
  std::int64_t t = 0;
  for (int i = 0; i < 100; ++i) {  // 1 s with half lost
    seq += 2;
    r.take(3, seq, t += 10 * kMs);
  }
  EXPECT_NEAR(r.stats.snapshot(t).counters.loss_pct, 50.f, 1.f);
  for (int i = 0; i < 1200; ++i) r.take(3, ++seq, t += 10 * kMs);  // 12 s lossless
  EXPECT_FLOAT_EQ(r.stats.snapshot(t).counters.loss_pct, 0.f);
  EXPECT_EQ(r.stats.snapshot(t).counters.lost, 99u) << "the total is kept";
}

TEST(LinkStats, RatesPerTypeOverTheLastSecond) {
  LinkStats s;
  for (int i = 0; i < 10; ++i) {
    s.on_accepted(MessageType::heartbeat, SeqVerdict::in_order, 50, 100 * kMs * i);
    if (i >= 5 && i < 9)
      s.on_accepted(MessageType::chunk, SeqVerdict::in_order, 1000, 100 * kMs * i);
  }
  auto snap = s.snapshot(900 * kMs);
  EXPECT_FLOAT_EQ(snap.rate_hz[static_cast<int>(MessageType::heartbeat)], 10.f);
  EXPECT_FLOAT_EQ(snap.rate_hz[static_cast<int>(MessageType::chunk)], 4.f);
  EXPECT_FLOAT_EQ(snap.rate_hz[static_cast<int>(MessageType::command)], 0.f);
  EXPECT_FLOAT_EQ(snap.rx_bytes_per_s, 10 * 50 + 4 * 1000);
  // 0.5 s later the heartbeats before 0.4 s have left the one-second window.
  snap = s.snapshot(1400 * kMs);
  EXPECT_FLOAT_EQ(snap.rate_hz[static_cast<int>(MessageType::heartbeat)], 6.f);
  EXPECT_FLOAT_EQ(snap.rate_hz[static_cast<int>(MessageType::chunk)], 4.f);
  snap = s.snapshot(10 * kS);
  EXPECT_FLOAT_EQ(snap.rate_hz[static_cast<int>(MessageType::heartbeat)], 0.f);
  EXPECT_FLOAT_EQ(snap.rx_bytes_per_s, 0.f);
  EXPECT_EQ(snap.counters.received, 14u);
}

TEST(LinkStats, RttIsSmoothedAsInRfc6298) {
  LinkStats s;
  s.on_rtt(100 * kMs);
  EXPECT_FLOAT_EQ(s.snapshot(0).counters.rtt_ms, 100.f);
  s.on_rtt(200 * kMs);
  EXPECT_FLOAT_EQ(s.snapshot(0).counters.rtt_ms, 112.5f);
  s.on_rtt(200 * kMs);
  EXPECT_FLOAT_EQ(s.snapshot(0).counters.rtt_ms, 112.5f + 0.125f * 87.5f);
  for (int i = 0; i < 200; ++i) s.on_rtt(40 * kMs);
  EXPECT_NEAR(s.snapshot(0).counters.rtt_ms, 40.f, 0.01f);
}

TEST(LinkStats, SinceHeardCountsFromTheLastAcceptedDatagram) {
  LinkStats s;
  s.on_accepted(MessageType::heartbeat, SeqVerdict::new_session, 50, 3 * kS);
  EXPECT_FLOAT_EQ(s.snapshot(3 * kS + 250 * kMs).counters.since_heard_ms, 250.f);
  s.on_rejected(DropReason::bad_tag, 4 * kS);  // rejections are not "hearing"
  EXPECT_FLOAT_EQ(s.snapshot(5 * kS).counters.since_heard_ms, 2000.f);
}

TEST(LinkStats, NewSessionKeepsTheLossOfTheOldOne) {
  Receiver r;
  r.take(1, 1, 0);
  r.take(1, 5, kMs);  // 3 missing in session 1
  r.take(2, 1, 2 * kMs);
  r.take(2, 3, 3 * kMs);  // 1 missing in session 2
  const auto snap = r.stats.snapshot(3 * kMs);
  EXPECT_EQ(snap.counters.lost, 4u);
  EXPECT_EQ(snap.sessions_seen, 2u);
  EXPECT_EQ(snap.counters.received, 4u);
}

}  // namespace
}  // namespace vireo::protocol
