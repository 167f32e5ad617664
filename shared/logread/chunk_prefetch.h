/// @file
/// Chunks decompressed on a helper thread, a few ahead of the reader, handed over in order: on a
/// machine with a second core, decompressing the next chunks overlaps with scanning this one's
/// messages (vireo-log export; docs/vireo-log.md, "Speed").
///
/// Thread-safety: one reader calls next(); the helper thread is the object's own and is joined by
/// the destructor (which stops it first, so leaving early is cheap).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <span>
#include <thread>
#include <vector>

#include "flightlog/records.h"
#include "flightlog/result.h"
#include "flightlog/summary_reader.h"

namespace vireo::logread {

class ChunkPrefetch {
 public:
  /// Starts decompressing `chunks` (pointing into the file's summary) of `file`, at most `ahead`
  /// ahead of next(). `file` and the indexes outlive this object.
  ChunkPrefetch(std::span<const std::uint8_t> file,
                std::vector<const flightlog::ChunkIndex*> chunks, std::size_t ahead = 4);
  ~ChunkPrefetch();
  ChunkPrefetch(const ChunkPrefetch&) = delete;
  ChunkPrefetch& operator=(const ChunkPrefetch&) = delete;

  /// The next chunk's decompressed records (or why it could not be read), in the order given;
  /// nullopt after the last.
  std::optional<flightlog::Result<flightlog::Bytes>> next();

 private:
  void run();

  std::span<const std::uint8_t> file_;
  std::vector<const flightlog::ChunkIndex*> chunks_;
  std::size_t ahead_;
  std::size_t taken_ = 0;  ///< chunks handed to the reader

  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<flightlog::Result<flightlog::Bytes>> ready_;  ///< under mutex_
  bool stop_ = false;                                      ///< under mutex_
  std::thread thread_;                                     ///< last: started when all is set
};

}  // namespace vireo::logread
