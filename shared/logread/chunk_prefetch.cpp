#include "logread/chunk_prefetch.h"

#include <utility>

namespace vireo::logread {

ChunkPrefetch::ChunkPrefetch(std::span<const std::uint8_t> file,
                             std::vector<const flightlog::ChunkIndex*> chunks, std::size_t ahead)
    : file_(file), chunks_(std::move(chunks)), ahead_(ahead < 1 ? 1 : ahead) {
  thread_ = std::thread([this] { run(); });
}

ChunkPrefetch::~ChunkPrefetch() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void ChunkPrefetch::run() {
  for (const flightlog::ChunkIndex* index : chunks_) {
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || ready_.size() < ahead_; });
      if (stop_) return;
    }
    auto records = flightlog::read_chunk_at(file_, *index);  // the work, outside the lock
    {
      std::lock_guard lock(mutex_);
      ready_.push_back(std::move(records));
    }
    changed_.notify_all();
  }
}

std::optional<flightlog::Result<flightlog::Bytes>> ChunkPrefetch::next() {
  if (taken_ == chunks_.size()) return std::nullopt;
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return !ready_.empty(); });
  auto out = std::move(ready_.front());
  ready_.pop_front();
  ++taken_;
  lock.unlock();
  changed_.notify_all();
  return out;
}

}  // namespace vireo::logread
