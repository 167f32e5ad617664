/// @file
/// The flight recorder (issue 17): link messages into an MCAP file (shared/flightlog), each topic a
/// channel of JSON messages with the message type's JSON Schema (shared/logjson), on a thread of
/// its own so that no vision or control loop ever waits for the disk.
///
/// - record() only queues (bounded): when the queue is full the message is dropped and counted,
///   never waited for.
/// - A chunk is closed, written and flushed to the disk (fdatasync) at least every
///   `max_unwritten` (0.5 s), whether messages keep coming or not: a kill -9 or a power cut loses
///   at most that much; the streamed reader reads such a file to its last complete chunk.
/// - A write that fails (a full disk) stops the recording with the reason in stats().error; the
///   messages after it are counted as dropped; the caller (the flight) goes on.
/// - Log times are the caller's (the source time in ns, never 0: the Unix epoch for live
///   flights); a message with a log time of 0 or less is refused and counted.
///
/// Thread-safety: record(), attach() and stats() from any thread; close() from one.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <variant>
#include <vector>

#include "base/result.h"
#include "flightlog/writer.h"
#include "protocol/schema.h"
#include "recorder/log_records.h"

namespace vireo::recorder {

struct RecorderOptions {
  std::size_t queue_capacity = 8192;  ///< messages waiting for the thread; beyond: dropped
  std::chrono::milliseconds max_unwritten{500};  ///< the most a crash may lose
  std::string profile = "vireo";                 ///< the MCAP header's profile
};

struct RecorderStats {
  std::uint64_t written = 0;           ///< messages in the file (or its open chunk)
  std::uint64_t dropped_full = 0;      ///< refused: the queue was full
  std::uint64_t dropped_failed = 0;    ///< refused: the recording had stopped on an error
  std::uint64_t dropped_bad_time = 0;  ///< refused: log time 0 or less
  std::uint64_t bytes = 0;             ///< bytes the file holds
  std::string error;                   ///< why the recording stopped; empty while it runs
};

class Recorder {
 public:
  /// Creates `file` and writes the header and `metadata` ("vireo" metadata record). Refuses a
  /// file that exists (a log is never overwritten) and names the path in every error.
  static base::Result<std::unique_ptr<Recorder>, std::string> open(
      const std::filesystem::path& file, RecorderOptions options,
      const flightlog::StringMap& metadata);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Queues `message` on `topic` (its channel is made at the first message). Never blocks on
  /// the disk.
  void record(std::string_view topic, std::int64_t log_time_ns, const protocol::Message& message);
  /// Queues an event on kEventsTopic.
  void record_event(std::int64_t log_time_ns, LogEvent event);
  /// Queues an image on `topic` (foxglove.CompressedImage, stamped with the log time).
  void record_image(std::string_view topic, std::int64_t log_time_ns, CompressedImage image);
  /// Queues a file to keep whole in the log (a controller definition as it was installed); a log
  /// time of 0 or less is refused and counted like a message's.
  void attach(std::string name, std::string media_type, std::int64_t log_time_ns,
              std::vector<std::uint8_t> data);
  /// Queues a further metadata record (what is known only once the flight runs: the source's
  /// cameras, the clock's offset).
  void add_metadata(std::string name, flightlog::StringMap metadata);
  /// Writes what is queued, the summary and the footer, and closes the file. Idempotent.
  void close();

  RecorderStats stats() const;
  const std::filesystem::path& file() const { return file_; }

 private:
  using Payload = std::variant<protocol::Message, LogEvent, CompressedImage>;
  struct Item {
    std::string topic;
    std::int64_t log_time_ns = 0;
    Payload payload;
  };
  using Work = std::variant<Item, flightlog::Attachment, flightlog::Metadata>;

  Recorder(const std::filesystem::path& file, std::FILE* out, RecorderOptions options);
  void enqueue(std::string_view topic, std::int64_t log_time_ns, Payload payload);
  void run();
  /// False when the recording failed on it.
  bool write(Item& item);
  /// Closes the open chunk and puts what was written on the disk (fflush, fdatasync); false
  /// (and the recording stopped) when that fails.
  bool close_chunk_and_sync();
  bool sync();
  void sink(std::span<const std::uint8_t> bytes);
  void fail(const std::string& why);

  const std::filesystem::path file_;
  std::FILE* out_;
  const RecorderOptions options_;
  // The thread's own (and the constructor's, before the thread starts).
  bool failed_ = false;
  std::uint64_t bytes_ = 0;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Work> queue_;
  bool closing_ = false;
  RecorderStats stats_;  ///< under mutex_

  flightlog::Writer writer_;  ///< after what its sink uses
  // The thread's own.
  std::map<std::string, std::uint16_t, std::less<>> channels_;  ///< topic -> channel id
  std::map<std::string, std::uint16_t, std::less<>> schemas_;   ///< schema name -> id
  std::map<std::uint16_t, std::uint32_t> sequence_;             ///< per channel
  std::optional<std::chrono::steady_clock::time_point> chunk_opened_;

  std::thread thread_;  ///< last: started when the rest is ready
};

}  // namespace vireo::recorder
