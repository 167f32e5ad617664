/// @file
/// What `vireo-log info` prints, as values: the time span, each channel's count, rate and first
/// and last time, the attachments and the metadata. From the summary's indexes (MessageIndex
/// records, which lie uncompressed next to their chunks) when the file has one: no chunk is
/// decompressed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "logread/log.h"

namespace vireo::logread {

struct ChannelSummary {
  std::uint16_t id = 0;
  std::string topic;
  std::string schema;  ///< the schema's name ("vireo.tracking_state"); empty for none
  std::uint64_t count = 0;
  std::uint64_t first_ns = 0, last_ns = 0;  ///< log times; 0 when count is 0
  double rate_hz = 0;                       ///< (count - 1) / (last - first); 0 below 2 messages
};

struct Summary {
  std::uint64_t start_ns = 0, end_ns = 0;  ///< first and last message's log time
  std::uint64_t messages = 0;
  std::vector<ChannelSummary> channels;  ///< by channel id
  /// Indexes that could not be read; counts that differ from the Statistics record.
  std::vector<std::string> problems;
};

Summary summarize(const Log& log);

/// "controllers/<slot>.v<version>.json" split; false for other names.
bool parse_controller_name(const std::string& name, std::string& slot, std::uint64_t& version);

}  // namespace vireo::logread
