// The replay window: ordering, duplicates, age, sessions, and the count of missing numbers.

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>

#include "protocol/replay.h"

namespace vireo::protocol {
namespace {

constexpr std::uint32_t kS = 0xC0FFEE;
constexpr std::int64_t kT = 1'000'000;

TEST(ReplayWindow, FirstDatagramStartsASession) {
  ReplayWindow w;
  EXPECT_EQ(w.check_and_mark(kS, 1, kT), SeqVerdict::new_session);
  EXPECT_EQ(w.session_id(), kS);
  EXPECT_EQ(w.missing(), 0u);
}

TEST(ReplayWindow, InOrderIsAcceptedAndDuplicatesAreNot) {
  ReplayWindow w;
  w.check_and_mark(kS, 1, kT);
  for (std::uint32_t s = 2; s <= 1000; ++s) {
    ASSERT_EQ(w.check_and_mark(kS, s, kT + s), SeqVerdict::in_order) << s;
  }
  EXPECT_EQ(w.missing(), 0u);
  for (std::uint32_t s = 1000 - ReplayWindow::kWindow + 1; s <= 1000; ++s) {
    EXPECT_EQ(w.check_and_mark(kS, s, kT + s), SeqVerdict::duplicate) << s;
  }
  EXPECT_EQ(w.check_and_mark(kS, 1000 - ReplayWindow::kWindow, kT), SeqVerdict::too_old);
  EXPECT_EQ(w.check_and_mark(kS, 1, kT), SeqVerdict::too_old);
  EXPECT_EQ(w.missing(), 0u);
}

TEST(ReplayWindow, ReorderedWithinTheWindowIsAcceptedOnce) {
  ReplayWindow w;
  w.check_and_mark(kS, 1, kT);
  EXPECT_EQ(w.check_and_mark(kS, 100, kT), SeqVerdict::in_order);
  EXPECT_EQ(w.missing(), 98u);
  // 100 - 63 = 37 is the oldest still inside the window; 36 is behind it.
  EXPECT_EQ(w.check_and_mark(kS, 37, kT), SeqVerdict::reordered);
  EXPECT_EQ(w.check_and_mark(kS, 37, kT), SeqVerdict::duplicate);
  EXPECT_EQ(w.check_and_mark(kS, 36, kT), SeqVerdict::too_old);
  EXPECT_EQ(w.check_and_mark(kS, 99, kT), SeqVerdict::reordered);
  EXPECT_EQ(w.missing(), 96u);
  EXPECT_EQ(w.check_and_mark(kS, 100, kT), SeqVerdict::duplicate);
}

TEST(ReplayWindow, ExactlySixtyFourBehindIsTooOld) {
  ReplayWindow w;
  w.check_and_mark(kS, 1, kT);
  w.check_and_mark(kS, 65, kT);
  EXPECT_EQ(w.check_and_mark(kS, 2, kT), SeqVerdict::reordered);  // 63 behind
  EXPECT_EQ(w.check_and_mark(kS, 1, kT), SeqVerdict::too_old);    // 64 behind (and seen)
  w.check_and_mark(kS, 66, kT);
  EXPECT_EQ(w.check_and_mark(kS, 2, kT), SeqVerdict::too_old);  // 64 behind
}

TEST(ReplayWindow, ALongJumpClearsTheWindow) {
  ReplayWindow w;
  w.check_and_mark(kS, 1, kT);
  w.check_and_mark(kS, 2, kT);
  EXPECT_EQ(w.check_and_mark(kS, 1002, kT), SeqVerdict::in_order);
  EXPECT_EQ(w.missing(), 999u);
  EXPECT_EQ(w.check_and_mark(kS, 1002 - 63, kT), SeqVerdict::reordered);
  EXPECT_EQ(w.check_and_mark(kS, 1001, kT), SeqVerdict::reordered);
  EXPECT_EQ(w.check_and_mark(kS, 1002, kT), SeqVerdict::duplicate);
  EXPECT_EQ(w.missing(), 997u);
}

TEST(ReplayWindow, MissingCountsGapsAndShrinksAsLatePacketsFillThem) {
  ReplayWindow w;
  w.check_and_mark(kS, 1, kT);
  // 2..20 with every third one held back.
  std::vector<std::uint32_t> held;
  for (std::uint32_t s = 2; s <= 20; ++s) {
    if (s % 3 == 0) {
      held.push_back(s);
    } else {
      w.check_and_mark(kS, s, kT);
    }
  }
  ASSERT_EQ(held.size(), 6u);
  EXPECT_EQ(w.missing(), 6u);
  for (std::size_t i = 0; i < held.size(); ++i) {
    EXPECT_EQ(w.check_and_mark(kS, held[i], kT), SeqVerdict::reordered);
    EXPECT_EQ(w.missing(), 5u - i);
  }
  // Duplicates of the late ones do not take the count below zero or change it.
  for (auto s : held) EXPECT_EQ(w.check_and_mark(kS, s, kT), SeqVerdict::duplicate);
  EXPECT_EQ(w.missing(), 0u);
}

TEST(ReplayWindow, RandomShuffleWithinTheWindowAcceptsEachNumberOnce) {
  std::mt19937_64 rng(21);
  for (int round = 0; round < 50; ++round) {
    ReplayWindow w;
    w.check_and_mark(kS, 1, kT);
    std::vector<std::uint32_t> seqs(2000);
    std::iota(seqs.begin(), seqs.end(), 2u);
    // Local shuffles: nothing moves more than 30 places, so everything stays inside the window.
    for (std::size_t i = 0; i + 30 < seqs.size(); i += 30) {
      std::shuffle(seqs.begin() + i, seqs.begin() + i + 30, rng);
    }
    std::vector<std::uint32_t> with_dups;
    for (auto s : seqs) {
      with_dups.push_back(s);
      if (rng() % 5 == 0) with_dups.push_back(s);
    }
    std::set<std::uint32_t> accepted_set;
    int dups = 0;
    for (auto s : with_dups) {
      const SeqVerdict v = w.check_and_mark(kS, s, kT);
      if (accepted(v)) {
        ASSERT_TRUE(accepted_set.insert(s).second) << "accepted twice: " << s;
      } else {
        ASSERT_EQ(v, SeqVerdict::duplicate);
        ++dups;
      }
    }
    EXPECT_EQ(accepted_set.size(), seqs.size());
    EXPECT_EQ(dups, static_cast<int>(with_dups.size() - seqs.size()));
    EXPECT_EQ(w.missing(), 0u);
  }
}

TEST(ReplayWindow, NewSessionNeedsALaterSendTime) {
  ReplayWindow w;
  w.check_and_mark(kS, 1, kT);
  w.check_and_mark(kS, 2, kT + 100);
  // A capture of some other session stamped before what we have seen is refused...
  EXPECT_EQ(w.check_and_mark(kS + 1, 1, kT + 50), SeqVerdict::too_old);
  EXPECT_EQ(w.check_and_mark(kS + 1, 1, kT + 100), SeqVerdict::too_old);
  EXPECT_EQ(w.session_id(), kS);
  // ...a restarted sender with a later clock is taken, with a fresh window and count.
  w.check_and_mark(kS, 10, kT + 150);
  ASSERT_EQ(w.missing(), 7u);
  EXPECT_EQ(w.check_and_mark(kS + 1, 1, kT + 150), SeqVerdict::too_old);  // latest is now +150
  EXPECT_EQ(w.check_and_mark(kS + 1, 1, kT + 151), SeqVerdict::new_session);
  EXPECT_EQ(w.session_id(), kS + 1);
  EXPECT_EQ(w.missing(), 0u);
  EXPECT_EQ(w.check_and_mark(kS + 1, 2, kT + 152), SeqVerdict::in_order);
}

TEST(ReplayWindow, OlderSessionIsRejectedOnceANewerOneWasSeen) {
  ReplayWindow w;
  for (std::uint32_t s = 1; s <= 10; ++s) w.check_and_mark(kS, s, kT + s);
  EXPECT_EQ(w.check_and_mark(kS + 7, 1, kT + 1000), SeqVerdict::new_session);
  // Everything of the old session, fresh sequence numbers included, is now too old.
  for (std::uint32_t s = 1; s <= 20; ++s) {
    EXPECT_EQ(w.check_and_mark(kS, s, kT + s), SeqVerdict::too_old) << s;
  }
  EXPECT_EQ(w.check_and_mark(kS, 11, kT + 999), SeqVerdict::too_old);
  EXPECT_EQ(w.session_id(), kS + 7);
  EXPECT_EQ(w.check_and_mark(kS + 7, 2, kT + 1001), SeqVerdict::in_order);
}

}  // namespace
}  // namespace vireo::protocol
