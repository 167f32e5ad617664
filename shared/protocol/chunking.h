/// @file
/// Transfers larger than one datagram: split into Chunk messages, reassembled with a timeout and a
/// hard memory cap whatever arrives.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <vector>

#include "protocol/schema.h"

namespace vireo::protocol {

inline constexpr std::size_t kMaxChunksPerTransfer = 1024;

/// Splits `data` into chunks of at most kMaxChunkDataBytes.
/// Precondition: data.size() <= kMaxChunksPerTransfer * kMaxChunkDataBytes.
std::vector<Chunk> split(std::uint32_t transfer_id, ContentKind content,
                         std::span<const std::uint8_t> data);

struct Transfer {
  std::uint32_t transfer_id = 0;
  ContentKind content = ContentKind::blob;
  std::vector<std::uint8_t> data;
};

struct ReassemblyLimits {
  std::size_t max_bytes_in_flight = 4u << 20;  ///< sum of total_bytes of incomplete transfers
  std::size_t max_transfers_in_flight = 8;
  std::int64_t timeout_ns = 2'000'000'000;
};

struct ReassemblyStats {
  std::uint64_t completed = 0;
  std::uint64_t timed_out = 0;  ///< incomplete sets dropped for age
  std::uint64_t evicted = 0;    ///< incomplete sets dropped to make room
  std::uint64_t rejected = 0;   ///< chunks inconsistent with their set or with the limits
  std::uint64_t duplicate_chunks = 0;
};

/// Not thread-safe.
class Reassembler {
 public:
  explicit Reassembler(ReassemblyLimits limits = {}) : limits_(limits) {}

  /// Adds one chunk; returns the transfer when this chunk completes it.
  std::optional<Transfer> add(const Chunk& c, std::int64_t now_ns);
  /// Drops incomplete transfers older than the timeout.
  void expire(std::int64_t now_ns);

  const ReassemblyStats& stats() const { return stats_; }
  std::size_t bytes_in_flight() const { return bytes_in_flight_; }
  std::size_t transfers_in_flight() const { return pending_.size(); }

 private:
  struct Pending {
    ContentKind content;
    std::uint16_t count;
    std::uint32_t total_bytes;
    std::uint32_t received_bytes = 0;
    std::uint16_t received = 0;
    std::int64_t first_ns;
    std::vector<std::uint8_t> data;
    std::vector<bool> have;
  };
  void drop(std::map<std::uint32_t, Pending>::iterator it);

  ReassemblyLimits limits_;
  ReassemblyStats stats_;
  std::map<std::uint32_t, Pending> pending_;
  std::size_t bytes_in_flight_ = 0;
  /// Ids of the last transfers delivered, so late copies of their chunks are not taken for a new
  /// set (which a single-chunk transfer would complete, delivering it twice).
  static constexpr std::size_t kRecentCompleted = 64;
  std::array<std::uint32_t, kRecentCompleted> recent_completed_{};
  std::size_t recent_count_ = 0;
  std::size_t recent_next_ = 0;
  bool recently_completed(std::uint32_t id) const;
};

}  // namespace vireo::protocol
