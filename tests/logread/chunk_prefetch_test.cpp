// logread::ChunkPrefetch: the chunks come back in the order given, each exactly as read_chunk_at
// reads it (a bad one with its error, in its place), and leaving early stops the helper thread.
#include "logread/chunk_prefetch.h"

#include <gtest/gtest.h>

#include "log_fixture.h"

namespace vireo::logread {
namespace {

using namespace vireo::logread::logtest;

struct Chunks {
  TempDir dir;
  fs::path file = dir.path / "flight.mcap";
  Written written = write_log(file);
  std::vector<std::uint8_t> bytes = read_bytes(file);
  flightlog::FileSummary summary = *flightlog::read_summary(bytes);
  std::vector<const flightlog::ChunkIndex*> all() const {
    std::vector<const flightlog::ChunkIndex*> out;
    for (const auto& c : summary.chunk_indexes) out.push_back(&c);
    return out;
  }
};

TEST(ChunkPrefetch, EveryChunkInOrderExactlyAsReadChunkAtReadsIt) {
  Chunks c;
  ASSERT_GE(c.summary.chunk_indexes.size(), 5u);  // more than it reads ahead
  ChunkPrefetch prefetch(c.bytes, c.all(), 2);
  for (const auto* index : c.all()) {
    auto got = prefetch.next();
    ASSERT_TRUE(got.has_value());
    auto want = flightlog::read_chunk_at(c.bytes, *index);
    ASSERT_TRUE(want.ok());
    ASSERT_TRUE(got->ok()) << got->error().message;
    EXPECT_EQ(**got, *want);
  }
  EXPECT_FALSE(prefetch.next().has_value());
}

TEST(ChunkPrefetch, ABadChunkComesInItsPlaceWithItsError) {
  Chunks c;
  const auto& second = c.summary.chunk_indexes.at(1);
  c.bytes[second.chunk_start_offset + second.chunk_length / 2] ^= 0x10;
  ChunkPrefetch prefetch(c.bytes, c.all());
  auto first = prefetch.next();
  ASSERT_TRUE(first.has_value() && first->ok());
  auto bad = prefetch.next();
  ASSERT_TRUE(bad.has_value());
  ASSERT_FALSE(bad->ok());
  EXPECT_EQ(bad->error().message, flightlog::read_chunk_at(c.bytes, second).error().message);
  auto third = prefetch.next();
  ASSERT_TRUE(third.has_value() && third->ok());
}

TEST(ChunkPrefetch, LeavingEarlyOrTakingNothingStopsCleanly) {
  Chunks c;
  { ChunkPrefetch untouched(c.bytes, c.all(), 1); }
  ChunkPrefetch one(c.bytes, c.all(), 1);
  ASSERT_TRUE(one.next().has_value());
  ChunkPrefetch none(c.bytes, {}, 3);
  EXPECT_FALSE(none.next().has_value());
}

}  // namespace
}  // namespace vireo::logread
