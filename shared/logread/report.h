/// @file
/// The text `vireo-log info` and `vireo-log events` print (docs/vireo-log.md shows it), made from
/// values so that tests compare it and the tool only prints it.
#pragma once

#include <cstdint>
#include <string>

#include "logread/events.h"
#include "logread/log.h"
#include "logread/summary.h"

namespace vireo::logread {

/// "2026-12-21T23:56:13.123456789Z": `ns` since the Unix epoch, UTC.
std::string utc(std::uint64_t ns);

/// "crashed or cut short: recovered N messages, B of S bytes; reader: <error>"; "" when whole.
std::string recovery_line(const Log& log);

/// The whole `info` text: file, span, channels, events, controllers, attachments, metadata.
/// `events` as read_events() gave them; the first `first_events` are listed.
std::string info_text(const Log& log, const Summary& summary, const Events& events,
                      std::size_t first_events = 5);

/// One event: seconds from `start_ns`, UTC, kind, text and the fields that are set.
std::string event_line(const Event& e, std::uint64_t start_ns);

}  // namespace vireo::logread
