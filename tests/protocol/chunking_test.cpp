// Splitting and reassembly of transfers larger than one datagram.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "protocol/chunking.h"
#include "protocol/codec.h"
#include "protocol/frame.h"

namespace vireo::protocol {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::size_t kMaxTransferBytes = kMaxChunksPerTransfer * kMaxChunkDataBytes;

std::vector<std::uint8_t> pattern(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> v(n);
  for (auto& b : v) b = static_cast<std::uint8_t>(rng());
  return v;
}

class ChunkSizes : public ::testing::TestWithParam<std::size_t> {};

TEST_P(ChunkSizes, SplitAndReassembleInOrder) {
  const std::size_t n = GetParam();
  const auto data = pattern(n, static_cast<std::uint32_t>(n));
  const auto chunks = split(42, ContentKind::thumbnail_jpeg, data);
  const std::size_t expected_count = n == 0 ? 1 : (n + kMaxChunkDataBytes - 1) / kMaxChunkDataBytes;
  ASSERT_EQ(chunks.size(), expected_count);
  std::size_t sum = 0;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    const Chunk& c = chunks[i];
    EXPECT_EQ(c.transfer_id, 42u);
    EXPECT_EQ(c.index, i);
    EXPECT_EQ(c.count, expected_count);
    EXPECT_EQ(c.total_bytes, n);
    EXPECT_EQ(c.content, ContentKind::thumbnail_jpeg);
    EXPECT_LE(c.data.size(), kMaxChunkDataBytes);
    if (i + 1 < chunks.size()) {
      EXPECT_EQ(c.data.size(), kMaxChunkDataBytes);
    }
    sum += c.data.size();
    // Every chunk, sealed, fits one datagram.
    EXPECT_LE(encode_payload(Message{c}).size(), kMaxPayloadBytes);
  }
  EXPECT_EQ(sum, n);

  Reassembler r;
  std::optional<Transfer> done;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    auto t = r.add(chunks[i], 0);
    if (i + 1 < chunks.size()) {
      ASSERT_FALSE(t) << "completed early at chunk " << i;
      EXPECT_EQ(r.transfers_in_flight(), 1u);
      EXPECT_EQ(r.bytes_in_flight(), n);
    } else {
      done = std::move(t);
    }
  }
  ASSERT_TRUE(done);
  EXPECT_EQ(done->transfer_id, 42u);
  EXPECT_EQ(done->content, ContentKind::thumbnail_jpeg);
  EXPECT_EQ(done->data, data);
  EXPECT_EQ(r.stats().completed, 1u);
  EXPECT_EQ(r.transfers_in_flight(), 0u);
  EXPECT_EQ(r.bytes_in_flight(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Sizes, ChunkSizes,
                         ::testing::Values(0, 1, 1279, 1280, 1281, 2560, 40000,
                                           kMaxTransferBytes - 1, kMaxTransferBytes));

TEST(Reassembler, RandomOrderWithDuplicates) {
  std::mt19937_64 rng(31);
  for (int round = 0; round < 200; ++round) {
    const std::size_t n = rng() % 60000;
    const auto data = pattern(n, round);
    auto chunks = split(round + 1, ContentKind::blob, data);
    std::vector<Chunk> feed;
    int dups = 0;
    for (const Chunk& c : chunks) {
      feed.push_back(c);
      while (rng() % 3 == 0) {
        feed.push_back(c);
        ++dups;
      }
    }
    std::shuffle(feed.begin(), feed.end(), rng);
    Reassembler r;
    int completions = 0;
    for (const Chunk& c : feed) {
      if (auto t = r.add(c, 0)) {
        ++completions;
        ASSERT_EQ(t->data, data) << "round " << round;
        ASSERT_EQ(t->transfer_id, static_cast<std::uint32_t>(round + 1));
      }
    }
    ASSERT_EQ(completions, 1) << "round " << round;
    EXPECT_EQ(r.stats().duplicate_chunks, static_cast<std::uint64_t>(dups));
    EXPECT_EQ(r.stats().rejected, 0u);
    EXPECT_EQ(r.transfers_in_flight(), 0u);
  }
}

TEST(Reassembler, InterleavedTransfersCompleteSeparately) {
  std::mt19937_64 rng(32);
  std::vector<std::vector<std::uint8_t>> datas;
  std::vector<Chunk> feed;
  for (std::uint32_t id = 1; id <= 5; ++id) {
    datas.push_back(pattern(5000 + id * 777, id));
    for (const Chunk& c : split(id, ContentKind::blob, datas.back())) feed.push_back(c);
  }
  std::shuffle(feed.begin(), feed.end(), rng);
  Reassembler r;
  std::vector<std::uint32_t> done;
  for (const Chunk& c : feed) {
    if (auto t = r.add(c, 0)) {
      EXPECT_EQ(t->data, datas[t->transfer_id - 1]);
      done.push_back(t->transfer_id);
    }
  }
  std::sort(done.begin(), done.end());
  EXPECT_EQ(done, (std::vector<std::uint32_t>{1, 2, 3, 4, 5}));
}

TEST(Reassembler, TimeoutDropsIncompleteSets) {
  ReassemblyLimits limits;
  limits.timeout_ns = 100 * kMs;
  Reassembler r(limits);
  const auto data = pattern(5000, 1);
  const auto chunks = split(9, ContentKind::blob, data);
  ASSERT_EQ(chunks.size(), 4u);
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(r.add(chunks[i], 0));
  r.expire(100 * kMs);  // exactly the timeout: still kept
  EXPECT_EQ(r.transfers_in_flight(), 1u);
  EXPECT_EQ(r.stats().timed_out, 0u);
  r.expire(100 * kMs + 1);
  EXPECT_EQ(r.transfers_in_flight(), 0u);
  EXPECT_EQ(r.bytes_in_flight(), 0u);
  EXPECT_EQ(r.stats().timed_out, 1u);
  // The last chunk, late, starts a new set that cannot complete; it times out in turn.
  EXPECT_FALSE(r.add(chunks[3], 150 * kMs));
  EXPECT_EQ(r.transfers_in_flight(), 1u);
  EXPECT_FALSE(r.add(chunks[0], 300 * kMs));  // add() expires first
  EXPECT_EQ(r.stats().timed_out, 2u);
  EXPECT_EQ(r.stats().completed, 0u);
}

TEST(Reassembler, OldestIncompleteSetIsEvictedForANewOne) {
  ReassemblyLimits limits;
  limits.max_transfers_in_flight = 3;
  Reassembler r(limits);
  const auto data = pattern(3000, 2);
  std::vector<std::vector<Chunk>> sets;
  for (std::uint32_t id = 1; id <= 4; ++id) {
    sets.push_back(split(id, ContentKind::blob, data));
    r.add(sets.back()[0], id * kMs);
    EXPECT_LE(r.transfers_in_flight(), 3u);
  }
  EXPECT_EQ(r.stats().evicted, 1u);
  // Set 1 was the oldest and is gone; 2..4 complete.
  for (std::uint32_t id = 2; id <= 4; ++id) {
    EXPECT_FALSE(r.add(sets[id - 1][1], 10 * kMs));
    EXPECT_TRUE(r.add(sets[id - 1][2], 10 * kMs)) << id;
  }
  EXPECT_FALSE(r.add(sets[0][1], 10 * kMs));
  EXPECT_FALSE(r.add(sets[0][2], 10 * kMs));
  EXPECT_EQ(r.stats().completed, 3u);
}

TEST(Reassembler, ByteLimitEvictsAndRefusesWhatCanNeverFit) {
  ReassemblyLimits limits;
  limits.max_bytes_in_flight = 10000;
  Reassembler r(limits);
  r.add(split(1, ContentKind::blob, pattern(6000, 1))[0], 0);
  EXPECT_EQ(r.bytes_in_flight(), 6000u);
  r.add(split(2, ContentKind::blob, pattern(6000, 2))[0], 1);
  EXPECT_EQ(r.bytes_in_flight(), 6000u);
  EXPECT_EQ(r.stats().evicted, 1u);
  r.add(split(3, ContentKind::blob, pattern(10001, 3))[0], 2);
  EXPECT_EQ(r.stats().rejected, 1u);
  EXPECT_EQ(r.bytes_in_flight(), 6000u);
}

TEST(Reassembler, LateCopiesOfADeliveredTransferDoNotRestartIt) {
  Reassembler r;
  const auto big = split(1, ContentKind::blob, pattern(4000, 1));
  for (const Chunk& c : big) r.add(c, 0);
  ASSERT_EQ(r.stats().completed, 1u);
  EXPECT_FALSE(r.add(big[1], 1));
  EXPECT_EQ(r.transfers_in_flight(), 0u);
  EXPECT_EQ(r.bytes_in_flight(), 0u);

  // Single-chunk transfers interleaved with late copies of each other: each is delivered once,
  // even when the copy comes after later transfers completed.
  std::vector<Chunk> small;
  for (std::uint32_t id = 10; id < 30; ++id)
    small.push_back(split(id, ContentKind::blob, pattern(100, id))[0]);
  int delivered = 0;
  for (std::size_t i = 0; i < small.size(); ++i) {
    delivered += r.add(small[i], 2).has_value();
    if (i >= 3) delivered += r.add(small[i - 3], 2).has_value();  // a copy three frames late
  }
  EXPECT_EQ(delivered, 20);
  EXPECT_EQ(r.stats().completed, 21u);
  EXPECT_EQ(r.transfers_in_flight(), 0u);
}

TEST(Reassembler, InconsistentChunksAreRejected) {
  Reassembler r;
  const auto good = split(5, ContentKind::blob, pattern(3000, 5));  // 3 chunks: 1280 1280 440
  auto bad = [&](auto mutate) {
    Chunk c = good[1];
    mutate(c);
    const auto before = r.stats().rejected;
    EXPECT_FALSE(r.add(c, 0));
    return r.stats().rejected - before;
  };
  EXPECT_EQ(bad([](Chunk& c) { c.count = 4; }), 1u);
  EXPECT_EQ(bad([](Chunk& c) { c.count = 0; }), 1u);
  EXPECT_EQ(bad([](Chunk& c) { c.index = 3; }), 1u);
  EXPECT_EQ(bad([](Chunk& c) { c.data.pop_back(); }), 1u);
  EXPECT_EQ(bad([](Chunk& c) { c.data.clear(); }), 1u);
  EXPECT_EQ(bad([](Chunk& c) { c.total_bytes = 2560; }), 1u);  // middle chunk would be the last
  EXPECT_EQ(bad([](Chunk& c) {
              c.total_bytes = static_cast<std::uint32_t>(kMaxTransferBytes + 1);
              c.count = kMaxChunksPerTransfer + 1;
            }),
            1u);
  EXPECT_EQ(bad([](Chunk& c) {
              c.total_bytes = 0xffffffffu;
              c.count = 0xffff;
            }),
            1u);
  EXPECT_EQ(r.transfers_in_flight(), 0u);

  // A chunk that is consistent on its own but disagrees with the set it claims to belong to.
  EXPECT_FALSE(r.add(good[0], 0));
  Chunk other = split(5, ContentKind::blob, pattern(4000, 6))[1];  // 4 chunks, same id
  EXPECT_FALSE(r.add(other, 0));
  Chunk wrong_kind = good[1];
  wrong_kind.content = ContentKind::thumbnail_jpeg;
  EXPECT_FALSE(r.add(wrong_kind, 0));
  EXPECT_EQ(r.stats().rejected, 10u);
  EXPECT_FALSE(r.add(good[1], 0));
  auto t = r.add(good[2], 0);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->data, pattern(3000, 5));
}

TEST(Reassembler, MemoryStaysBoundedWhateverArrives) {
  std::mt19937_64 rng(77);
  ReassemblyLimits limits;
  limits.max_bytes_in_flight = 256 * 1024;
  limits.max_transfers_in_flight = 6;
  limits.timeout_ns = 50 * kMs;
  Reassembler r(limits);
  std::size_t peak_bytes = 0, peak_sets = 0;
  std::int64_t now = 0;
  for (int i = 0; i < 30000; ++i) {
    now += static_cast<std::int64_t>(rng() % (2 * kMs));
    Chunk c;
    c.transfer_id = static_cast<std::uint32_t>(rng() % 5000);
    switch (rng() % 4) {
      case 0: {  // anything at all
        c.total_bytes = static_cast<std::uint32_t>(rng());
        c.count = static_cast<std::uint16_t>(rng());
        c.index = static_cast<std::uint16_t>(rng());
        c.data.resize(rng() % (kMaxChunkDataBytes + 1));
        break;
      }
      default: {  // a chunk consistent on its own, of a random (often large) transfer
        c.total_bytes = static_cast<std::uint32_t>(rng() % (kMaxTransferBytes + 1));
        c.count = static_cast<std::uint16_t>(
            c.total_bytes == 0 ? 1 : (c.total_bytes + kMaxChunkDataBytes - 1) / kMaxChunkDataBytes);
        c.index = static_cast<std::uint16_t>(rng() % c.count);
        const std::size_t begin = std::size_t{c.index} * kMaxChunkDataBytes;
        c.data.resize(std::min<std::size_t>(kMaxChunkDataBytes, c.total_bytes - begin));
        break;
      }
    }
    r.add(c, now);
    peak_bytes = std::max(peak_bytes, r.bytes_in_flight());
    peak_sets = std::max(peak_sets, r.transfers_in_flight());
    ASSERT_LE(r.bytes_in_flight(), limits.max_bytes_in_flight) << "chunk " << i;
    ASSERT_LE(r.transfers_in_flight(), limits.max_transfers_in_flight) << "chunk " << i;
  }
  // The limits were actually reached, so the assertions above tested something.
  EXPECT_GT(peak_bytes, limits.max_bytes_in_flight / 2);
  EXPECT_EQ(peak_sets, limits.max_transfers_in_flight);
  EXPECT_GT(r.stats().rejected, 5000u);
  EXPECT_GT(r.stats().evicted + r.stats().timed_out, 300u);
  r.expire(now + limits.timeout_ns + 1);
  EXPECT_EQ(r.bytes_in_flight(), 0u);
  EXPECT_EQ(r.transfers_in_flight(), 0u);
}

}  // namespace
}  // namespace vireo::protocol
