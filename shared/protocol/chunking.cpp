#include "protocol/chunking.h"

#include <algorithm>
#include <cassert>
#include <cstring>

namespace vireo::protocol {
namespace {

std::size_t expected_count(std::uint32_t total_bytes) {
  return total_bytes == 0 ? 1 : (total_bytes + kMaxChunkDataBytes - 1) / kMaxChunkDataBytes;
}

}  // namespace

std::vector<Chunk> split(std::uint32_t transfer_id, ContentKind content,
                         std::span<const std::uint8_t> data) {
  assert(data.size() <= kMaxChunksPerTransfer * kMaxChunkDataBytes);
  const auto total = static_cast<std::uint32_t>(data.size());
  const auto count = static_cast<std::uint16_t>(expected_count(total));
  std::vector<Chunk> chunks(count);
  for (std::uint16_t i = 0; i < count; ++i) {
    Chunk& c = chunks[i];
    c.transfer_id = transfer_id;
    c.index = i;
    c.count = count;
    c.total_bytes = total;
    c.content = content;
    const std::size_t begin = std::size_t{i} * kMaxChunkDataBytes;
    const std::size_t end = std::min<std::size_t>(begin + kMaxChunkDataBytes, total);
    c.data.assign(data.begin() + begin, data.begin() + end);
  }
  return chunks;
}

void Reassembler::drop(std::map<std::uint32_t, Pending>::iterator it) {
  bytes_in_flight_ -= it->second.total_bytes;
  pending_.erase(it);
}

std::optional<Transfer> Reassembler::add(const Chunk& c, std::int64_t now_ns) {
  expire(now_ns);
  const std::size_t count = expected_count(c.total_bytes);
  const std::size_t begin = std::size_t{c.index} * kMaxChunkDataBytes;
  const bool consistent =
      c.count == count && count <= kMaxChunksPerTransfer && c.index < count &&
      c.data.size() == std::min<std::size_t>(kMaxChunkDataBytes, c.total_bytes - begin);
  if (!consistent || c.total_bytes > limits_.max_bytes_in_flight) {
    ++stats_.rejected;
    return std::nullopt;
  }
  if (recently_completed(c.transfer_id)) {
    ++stats_.duplicate_chunks;  // a late copy of a set already delivered
    return std::nullopt;
  }

  auto it = pending_.find(c.transfer_id);
  if (it == pending_.end()) {
    // Make room: the oldest incomplete sets go first, so a stream of fresh frames always wins.
    while (!pending_.empty() && (pending_.size() >= limits_.max_transfers_in_flight ||
                                 bytes_in_flight_ + c.total_bytes > limits_.max_bytes_in_flight)) {
      auto oldest = std::min_element(pending_.begin(), pending_.end(), [](auto& a, auto& b) {
        return a.second.first_ns < b.second.first_ns;
      });
      drop(oldest);
      ++stats_.evicted;
    }
    Pending p{c.content, c.count, c.total_bytes, 0, 0, now_ns, {}, {}};
    p.data.resize(c.total_bytes);
    p.have.assign(c.count, false);
    bytes_in_flight_ += c.total_bytes;
    it = pending_.emplace(c.transfer_id, std::move(p)).first;
  }
  Pending& p = it->second;
  if (p.count != c.count || p.total_bytes != c.total_bytes || p.content != c.content) {
    ++stats_.rejected;
    return std::nullopt;
  }
  if (p.have[c.index]) {
    ++stats_.duplicate_chunks;
    return std::nullopt;
  }
  p.have[c.index] = true;
  ++p.received;
  if (!c.data.empty()) std::memcpy(p.data.data() + begin, c.data.data(), c.data.size());
  if (p.received < p.count) return std::nullopt;

  Transfer t{c.transfer_id, p.content, std::move(p.data)};
  drop(it);
  recent_completed_[recent_next_] = c.transfer_id;
  recent_next_ = (recent_next_ + 1) % kRecentCompleted;
  recent_count_ = std::min(recent_count_ + 1, kRecentCompleted);
  ++stats_.completed;
  return t;
}

bool Reassembler::recently_completed(std::uint32_t id) const {
  return std::find(recent_completed_.begin(), recent_completed_.begin() + recent_count_, id) !=
         recent_completed_.begin() + recent_count_;
}

void Reassembler::expire(std::int64_t now_ns) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (now_ns - it->second.first_ns > limits_.timeout_ns) {
      auto next = std::next(it);
      drop(it);
      ++stats_.timed_out;
      it = next;
    } else {
      ++it;
    }
  }
}

}  // namespace vireo::protocol
