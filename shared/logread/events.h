/// @file
/// The flight's events (the "/events" channel, recorder::LogEvent) and its images (channels of
/// foxglove.CompressedImage), read back from a log.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "logread/log.h"

namespace vireo::logread {

struct Event {
  std::uint64_t log_time_ns = 0;
  std::string kind, text;
  /// The other fields that are set (non-empty strings, non-zero numbers), in the schema's
  /// order, numbers as the JSON writes them.
  std::vector<std::pair<std::string, std::string>> fields;
};

struct Events {
  std::vector<Event> events;          ///< file order
  std::vector<std::string> problems;  ///< messages that are not events, chunks not read
};

/// Every event; none when the log has no events channel.
Events read_events(const Log& log);

struct Image {
  std::string topic;
  std::uint64_t log_time_ns = 0;
  std::string format;  ///< "jpeg", "png", ...
  std::vector<std::uint8_t> data;
};

/// Every image on the foxglove.CompressedImage channels, one at a time; the problems (not an
/// image, data not base64) are returned.
std::vector<std::string> for_each_image(const Log& log, const std::function<void(Image&&)>& fn);

}  // namespace vireo::logread
