/// @file
/// A flight log opened for reading (docs/vireo-log.md): through its summary when it has one,
/// else streamed to its last complete record, in which case it is marked as crashed or cut
/// short with what was recovered. Channels, schemas, attachments and metadata are known after
/// open(); messages are read per channel and lazily (only the chunks that hold the channel).
///
/// Pure: works on bytes; mapped_file.h gets them from a file. Thread-safety: const methods may be
/// called from several threads.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "base/result.h"
#include "flightlog/records.h"
#include "flightlog/summary_reader.h"

namespace vireo::logread {

/// What a file without a summary (a crash, a cut) still held.
struct Recovery {
  std::uint64_t complete_bytes = 0;  ///< through the last complete record
  std::uint64_t file_bytes = 0;
  std::uint64_t messages = 0;  ///< messages recovered
  std::string reader_error;    ///< why the streamed reader stopped
};

struct AttachmentInfo {
  std::string name;
  std::string media_type;
  std::uint64_t log_time_ns = 0;
  std::uint64_t size_bytes = 0;
};

class Log {
 public:
  /// `name` (the path) is used in every error; `owner` keeps `bytes` alive.
  static base::Result<Log, std::string> open(std::string name, std::span<const std::uint8_t> bytes,
                                             std::shared_ptr<const void> owner = nullptr);

  const std::string& name() const { return name_; }
  std::span<const std::uint8_t> bytes() const { return bytes_; }
  /// Set when the file has no summary: read streamed.
  const std::optional<Recovery>& recovery() const { return recovery_; }

  const std::vector<flightlog::Schema>& schemas() const { return schemas_; }
  const std::vector<flightlog::Channel>& channels() const { return channels_; }
  const std::vector<AttachmentInfo>& attachments() const { return attachments_; }
  const std::vector<flightlog::Metadata>& metadata() const { return metadata_; }
  /// Empty when the file was read streamed.
  const flightlog::FileSummary& summary() const { return summary_; }

  const flightlog::Channel* channel(std::string_view topic) const;
  const flightlog::Schema* schema_of(const flightlog::Channel& channel) const;

  using MessageFn = std::function<void(const flightlog::MessageView&)>;
  /// Every message of the channel in file order. Chunks that cannot be read are skipped, each
  /// named in the returned problems (empty: all read).
  std::vector<std::string> for_each_message(std::uint16_t channel_id, const MessageFn& fn) const;

 private:
  base::Result<bool, std::string> open_indexed();
  void open_streamed();

  std::string name_;
  std::span<const std::uint8_t> bytes_;
  std::shared_ptr<const void> owner_;
  std::optional<Recovery> recovery_;
  std::vector<flightlog::Schema> schemas_;
  std::vector<flightlog::Channel> channels_;
  std::vector<AttachmentInfo> attachments_;
  std::vector<flightlog::Metadata> metadata_;
  flightlog::FileSummary summary_;
  std::vector<flightlog::Message> streamed_;  ///< the messages, when read streamed
};

}  // namespace vireo::logread
